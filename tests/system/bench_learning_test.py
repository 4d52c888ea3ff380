#!/usr/bin/env python3
"""pushgrasp-exec bench-learning and pushgrasp-report learning on the fixture.

  bench_learning_test.py    (environment: PUSHGRASP_BIN_DIR, PUSHGRASP_TEST_DATA)

A short sequence (8 tasks, windows of 4) of the fixture's Bullet SSL model executed in ODE on the
ubiquitous map, with the world's model given as a file: the JSON shape (windows, control, final),
the same output for the same seed, every executed action learned (the distance to the
world's model stays in 0..1, the control's at the prior's), and the learning curve PNG; two tasks in the
arm world (the arm's own motions, Bullet), the arm world in ODE refused while it is not built. Then a prior of
another object class and a result file that is not a bench-learning result are refused with one
`error:` line, exit 2.
"""
import json
import os
import subprocess
import sys
import tempfile

BIN = os.environ["PUSHGRASP_BIN_DIR"]
DATA = os.environ["PUSHGRASP_TEST_DATA"]
EXEC = os.path.join(BIN, "pushgrasp-exec")
MAP = os.path.join(DATA, "reach.pgmap")
MODEL = os.path.join(DATA, "SSL.pgmodel")


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


def usage_error(r, what):
    check(r.returncode == 2 and r.stderr.startswith("error:") and r.stderr.count("\n") == 1,
          f"{what}: exit {r.returncode}, stderr {r.stderr!r}")


with tempfile.TemporaryDirectory() as tmp:
    # the world's own model: a small ODE push model (the bench learns one itself without --world-model)
    world = os.path.join(tmp, "SSL-ode.pgmodel")
    r = subprocess.run([os.path.join(BIN, "pushgrasp-learn"), "push", "--class", "SSL", "--engine", "ode", "--trials", "10",
                        "--quiet", "--out", world], capture_output=True, text=True, timeout=600)
    check(r.returncode == 0, f"learn push: {r.stderr}")
    args = [EXEC, "bench-learning", "--world", "point", "--engine", "ode", "--prior", MODEL, "--map", MAP,
            "--world-model", world, "--trials-model", world, "--tasks", "8", "--window", "4", "--seed", "3", "--push-weight", "20", "--json"]
    runs = [subprocess.run(args, capture_output=True, text=True, timeout=900) for _ in range(2)]
    for r in runs:
        check(r.returncode == 0, f"bench-learning failed ({r.returncode}): {r.stderr[-2000:]}")
    check(runs[0].stdout == runs[1].stdout, "same seed, different output")
    res = json.loads(runs[0].stdout)
    for key in ("windows", "control", "final", "experience", "engine", "world", "tasks"):
        check(key in res, f"missing {key}")
    check(res["experience"]["push_weight"] == 20, f"experience {res['experience']}")
    # the --help names every structured part of the JSON (and every key of final)
    help_text = " ".join(subprocess.run([EXEC, "bench-learning", "--help"], capture_output=True, text=True).stdout.split())
    for key in [k for k, v in res.items() if isinstance(v, (dict, list))] + ["world_model_stats"]:
        check(key in help_text, f"bench-learning --help does not name the JSON's {key}")
    for key in ("last_tasks", "success_rate", "control_success_rate", "tv_to_world", "tv_ratio"):
        check(key in help_text, f"bench-learning --help does not name final's {key}")
    for part in (res["windows"], res["control"]["windows"]):
        check([w["first_task"] for w in part] == [0, 4] and all(w["tasks"] == 4 for w in part), f"windows {part}")
        for w in part:
            check(set(w) >= {"first_task", "tasks", "success_rate", "mean_actions", "tv_to_world"}, f"keys {w}")
            check(0 <= w["success_rate"] <= 1 and w["mean_actions"] >= 0 and 0 <= w["tv_to_world"] <= 1, f"window {w}")
    fin = res["final"]
    # every task not reached is listed with its case and why it ended
    for part, name in ((res, "learning"), (res["control"], "control")):
        fails = part["failures"]
        rate = sum(w["success_rate"] * w["tasks"] for w in part["windows"]) / 8
        check(len(fails) == round(8 * (1 - rate)), f"{name}: {len(fails)} failures listed, success {rate}")
        for x in fails:
            check(0 <= x["task"] < 8 and x["case"] in ("random", "table IV case 1", "table IV case 2") and x["end"],
                  f"{name} failure {x}")
            check((x["case"] == "random") == (x["task"] % 4 != 0), f"{name} failure {x}: not the sequence's case")
            for k in ("start", "goal"):  # the end pose may be off the table (a fall)
                pose = x[k]
                check(0 <= pose["x_m"] <= 0.3 and 0 <= pose["y_m"] <= 0.3 and 0 <= pose["ori"] < 72, f"{name} failure {x}: {k}")
            check(set(x["end_pose"]) == {"x_m", "y_m", "ori"}, f"{name} failure {x}: end_pose")
    check(fin["outcomes_learned"] > 0 and fin["executed_pushes"] > 0, f"nothing learned: {fin}")
    check(fin["outcomes_refused"] == 0, f"refused outcomes: {fin}")
    # on this map mixed plans are mostly grasps: every executed action was learned (a push row that
    # saw only the outcome it already held keeps its distance), the control kept the prior's distance
    check(fin["outcomes_learned"] >= fin["executed_pushes"], f"pushes not learned: {fin}")
    check(0 <= fin["tv_to_world"] <= 1 and 0 <= fin["prior_tv_to_world"] <= 1, f"distances: {fin}")
    # the same file as both yardsticks: the same distances
    check(fin["tv_to_trials_model"] == fin["tv_to_world"] and fin["prior_tv_to_trials_model"] == fin["prior_tv_to_world"],
          f"two readings of one model: {fin}")
    check(res["world_model"] == world, f"world_model {res['world_model']}")
    check(all(w["tv_to_world"] == fin["prior_tv_to_world"] for w in res["control"]["windows"]), "control moved")

    # the default yardstick: a model learned now with the executor's own pushes in that world
    i = args.index("--world-model")
    own = args[:i] + args[i + 2:] + ["--world-trials", "2", "--world-grasp-trials", "1", "--no-control"]
    r = subprocess.run(own, capture_output=True, text=True, timeout=900)
    check(r.returncode == 0, f"bench-learning (own world model) failed: {r.stderr[-2000:]}")
    res_own = json.loads(r.stdout)
    check(res_own["world_model"] == "executor pushes, 2 per row, start yaw +-15 deg", f"world_model {res_own['world_model']}")
    # the yardstick changes the distances only: the same tasks, outcomes and success
    strip = lambda ws: [(w["success_rate"], w["mean_actions"]) for w in ws]
    check(strip(res_own["windows"]) == strip(res["windows"]), "another yardstick changed the run")
    check(res_own["final"]["tv_to_trials_model"] == fin["tv_to_trials_model"], "the trial model reading moved")
    check(0 <= res_own["final"]["tv_to_world"] <= 1, f"distance {res_own['final']}")
    # the grasp rows' yardstick: learned with the executor's grasps when no world model is given
    # (a push-only --world-model has none)
    check(fin["grasp_error_to_world"] is None and fin["prior_grasp_error_to_world"] is None, f"grasp yardstick: {fin}")
    g = res_own["final"]
    check(g["executed_grasps"] > 0 and 0 <= g["prior_grasp_error_to_world"] <= 1 and 0 <= g["grasp_error_to_world"] <= 1,
          f"grasp rows: {g}")

    result = os.path.join(tmp, "result.json")
    with open(result, "w") as f:
        f.write(runs[0].stdout)
    out = os.path.join(tmp, "report")
    r = subprocess.run([os.path.join(BIN, "pushgrasp-report"), "learning", result, "--out", out], capture_output=True,
                       text=True, timeout=120)
    check(r.returncode == 0, f"report learning: {r.stderr}")
    png = os.path.join(out, "learning.png")
    with open(png, "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "learning.png is not a PNG")

    # the arm world: the tasks made by the arm's own motions (Bullet), the same JSON
    arm = [EXEC, "bench-learning", "--world", "arm", "--engine", "bullet", "--prior", MODEL, "--map", MAP,
           "--world-model", world, "--trials-model", world, "--tasks", "2", "--window", "2", "--seed", "3",
           "--no-control", "--json"]
    r = subprocess.run(arm, capture_output=True, text=True, timeout=900)
    check(r.returncode == 0, f"bench-learning --world arm failed ({r.returncode}): {r.stderr[-2000:]}")
    res_arm = json.loads(r.stdout)
    check(res_arm["world"] == "arm" and res_arm["engine"] == "bullet", f"arm run: {res_arm['world']} {res_arm['engine']}")
    check(len(res_arm["windows"]) == 1 and res_arm["windows"][0]["tasks"] == 2, f"arm windows {res_arm['windows']}")
    fa = res_arm["final"]
    check(fa["executed_pushes"] + fa["executed_grasps"] > 0 and fa["outcomes_refused"] == 0, f"arm run learned nothing: {fa}")
    check(len(res_arm["failures"]) == round(2 * (1 - res_arm["windows"][0]["success_rate"])), f"arm failures {res_arm['failures']}")
    # the arm world in ODE: refused with one line while it is not built, otherwise run
    ode = arm[:]
    ode[ode.index("bullet")] = "ode"
    r = subprocess.run(ode[:ode.index("--tasks") + 1] + ["1"] + ode[ode.index("--tasks") + 2:], capture_output=True,
                       text=True, timeout=900)
    if r.returncode != 0:
        usage_error(r, "arm world in ODE")
        check("not implemented" in r.stderr, f"the refusal does not say why: {r.stderr!r}")
    else:
        check(json.loads(r.stdout)["engine"] == "ode", "arm world in ODE: engine")
    # a start yaw spread beyond half a yaw bin is refused in the arm world as in the point world
    r = subprocess.run(arm[:-1] + ["--world-yaw-spread", "20"], capture_output=True, text=True, timeout=120)
    usage_error(r, "yaw spread beyond the bin in the arm world")

    # a prior of another class
    other = os.path.join(tmp, "MMM.pgmodel")
    r = subprocess.run([os.path.join(BIN, "pushgrasp-learn"), "push", "--class", "MMM", "--trials", "1", "--quiet",
                        "--out", other], capture_output=True, text=True, timeout=600)
    check(r.returncode == 0, f"learn MMM: {r.stderr}")
    bad = args[:]
    bad[bad.index(MODEL)] = other
    r = subprocess.run(bad, capture_output=True, text=True, timeout=120)
    usage_error(r, "prior of another class")
    check("MMM" in r.stderr, f"the refusal does not name the class: {r.stderr!r}")
    # a result that is not one
    with open(os.path.join(tmp, "bad.json"), "w") as f:
        f.write('{"results": []}')
    r = subprocess.run([os.path.join(BIN, "pushgrasp-report"), "learning", os.path.join(tmp, "bad.json"), "--out", out],
                       capture_output=True, text=True, timeout=60)
    usage_error(r, "not a bench-learning result")
    with open(os.path.join(tmp, "corrupt.json"), "w") as f:
        f.write('{"windows": [')
    r = subprocess.run([os.path.join(BIN, "pushgrasp-report"), "learning", os.path.join(tmp, "corrupt.json"), "--out", out],
                       capture_output=True, text=True, timeout=60)
    usage_error(r, "corrupt JSON")
print("bench-learning ok")

#!/usr/bin/env python3
"""pushgrasp-exec bench: the JSON its readers depend on, and the planner modes it compares.

  exec_bench_test.py    (environment as for system_test.py: PUSHGRASP_BIN_DIR, PUSHGRASP_TEST_DATA)

Runs the benchmark once on the ubiquitous map and the fixture's SSL model (one run per table IV
case) and checks every row: keys, counts, rates in 0..1, and that with every push and grasp
reachable our rule with replanning reaches the goals of most random tasks in mixed mode. The optimal
policy's rows (--planner policy, ten random tasks) never replan and reach most goals in mixed mode.
Then a bad --mode, a bad --planner and out-of-range executor settings (config/executor.yaml) must
each give one `error:` line naming the key, exit 2.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

BIN = os.environ["PUSHGRASP_BIN_DIR"]
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.environ["PUSHGRASP_TEST_DATA"]


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


r = subprocess.run([os.path.join(BIN, "pushgrasp-exec"), "bench", "--runs", "1", "--mode", "push,mixed", "--json",
                    "--map", os.path.join(DATA, "reach.pgmap"), "--model", os.path.join(DATA, "SSL.pgmodel")],
                   capture_output=True, text=True, timeout=900)
check(r.returncode == 0, f"bench failed ({r.returncode}): {r.stderr[-2000:]}")
result = json.loads(r.stdout)
rows = result["results"]
timing = result["timing"]
check(len(timing) == len(rows) and all(t["sim_time_s"] >= 0 and t["wall_time_s"] > 0 and
                                       abs(t["real_time_factor"] - t["sim_time_s"] / t["wall_time_s"]) <
                                       1e-9 * max(1, t["real_time_factor"]) for t in timing), f"timing {timing}")
# CPU time of the executor's thread in the world's actions: measured, never more than the wall clock
check(all(0 < t["cpu_time_s"] <= t["wall_time_s"] + 1e-3 and
          abs(t["real_time_factor_cpu"] - t["sim_time_s"] / t["cpu_time_s"]) < 1e-9 * max(1, t["real_time_factor_cpu"])
          for t in timing), f"timing (cpu) {timing}")
keys = {"world", "engine", "tasks", "planner", "mode", "rule", "replanning", "runs", "reached", "success_rate",
        "mean_actions", "mean_replans", "mean_planned_probability", "arm_contacts", "table_contacts",
        "mean_tracking_error_m", "refused_actions"}
seen = set()
for row in rows:
    check(set(row) == keys, f"keys {sorted(row)}")
    check(row["planner"] == "rrt", f"the default planner is the RRT: {row}")
    check(row["tasks"] in ("table4", "random50") and row["mode"] in ("push", "mixed") and
          row["rule"] in ("paper", "ours"), f"row {row}")
    check(row["runs"] == (2 if row["tasks"] == "table4" else 50), f"runs {row}")
    # the point world has no arm: nothing but the pusher touches the object, no tracking
    check(row["world"] == "point" and row["engine"] == "bullet" and row["arm_contacts"] == 0 and
          row["table_contacts"] == 0 and row["mean_tracking_error_m"] == 0 and row["refused_actions"] == 0,
          f"point world row {row}")
    check(0 <= row["reached"] <= row["runs"], f"reached {row}")
    check(abs(row["success_rate"] - row["reached"] / row["runs"]) < 1e-12, f"rate {row}")
    check(0 <= row["mean_planned_probability"] <= 1, f"planned probability {row}")
    if not row["replanning"]:
        check(row["mean_replans"] == 0, f"open loop replanned: {row}")
    seen.add((row["tasks"], row["mode"], row["rule"], row["replanning"]))
check(len(seen) == 16, f"expected 2 task sets x 2 modes x 2 rules x replanning on/off, got {sorted(seen)}")
best = next(r for r in rows if r["tasks"] == "random50" and r["mode"] == "mixed" and r["rule"] == "ours"
            and r["replanning"])
check(best["success_rate"] >= 0.9, f"mixed, ours, replanning on the ubiquitous map: {best}")

# the optimal policy: one row per task set and mode, no rule, never a replan
r = subprocess.run([os.path.join(BIN, "pushgrasp-exec"), "bench", "--runs", "1", "--random", "10", "--mode", "push,mixed",
                    "--planner", "policy", "--json", "--map", os.path.join(DATA, "reach.pgmap"),
                    "--model", os.path.join(DATA, "SSL.pgmodel")], capture_output=True, text=True, timeout=900)
check(r.returncode == 0, f"policy bench failed ({r.returncode}): {r.stderr[-2000:]}")
rows = json.loads(r.stdout)["results"]
check(sorted((row["tasks"], row["mode"]) for row in rows) ==
      [("random10", "mixed"), ("random10", "push"), ("table4", "mixed"), ("table4", "push")], f"policy rows {rows}")
for row in rows:
    check(set(row) == keys and row["planner"] == "policy" and row["rule"] == "-", f"policy row {row}")
    check(row["mean_replans"] == 0 and 0 < row["mean_planned_probability"] <= 1, f"policy row {row}")
    check(row["runs"] == (2 if row["tasks"] == "table4" else 10), f"runs {row}")
mixed = next(row for row in rows if row["tasks"] == "random10" and row["mode"] == "mixed")
check(mixed["success_rate"] >= 0.9, f"the policy, mixed, on the ubiquitous map: {mixed}")

# --failures: every task not reached is printed with its reason and the command that runs it alone;
# that command, with the bench's map and model, ends the same way (the seed and the exact poses)
fixture = ["--map", os.path.join(DATA, "reach.pgmap"), "--model", os.path.join(DATA, "SSL.pgmodel")]
r = subprocess.run([os.path.join(BIN, "pushgrasp-exec"), "bench", "--runs", "1", "--random", "5", "--mode", "push",
                    "--rule", "paper", "--replanning", "no", "--failures", "--no-progress", *fixture],
                   capture_output=True, text=True, timeout=900)
check(r.returncode == 0, f"bench --failures failed ({r.returncode}): {r.stderr[-2000:]}")
lines = [l for l in r.stderr.splitlines() if not l.startswith("bench:")]
pairs = [(lines[i], lines[i + 1]) for i in range(len(lines) - 1) if lines[i + 1].startswith("  rerun: ")]
check(pairs and len(pairs) * 2 == len(lines), f"failure lines {lines}")
for failure, rerun in pairs[:3]:
    words = rerun.split("rerun: ", 1)[1].split("  (")[0].split()
    check(words[0] == "pushgrasp-exec", f"rerun {rerun}")
    alone = subprocess.run([os.path.join(BIN, words[0]), *words[1:], *fixture, "--json"], capture_output=True,
                           text=True, timeout=300)
    check(alone.returncode == 1, f"{rerun}: exit {alone.returncode} {alone.stderr[-1000:]}")
    message = json.loads(alone.stdout)["message"]
    check(failure.endswith(": " + message), f"the bench said {failure!r}, the task alone {message!r}")

for args, words in ((["bench", "--mode", "push,fly"], "fly"), (["--world", "point,lcm", "bench"], "lcm"),
                    (["--world", "point,point", "bench"], "twice"), (["bench", "--rule", "best"], "best"),
                    (["bench", "--replanning", "maybe"], "maybe"),
                    (["--world", "arm", "--engine", "mujoco", "bench"], "mujoco")):
    bad = subprocess.run([os.path.join(BIN, "pushgrasp-exec"), *args], capture_output=True, text=True, timeout=60)
    check(bad.returncode == 2 and bad.stderr.startswith("error:") and bad.stderr.count("\n") == 1 and words in bad.stderr,
          f"{args}: {bad.returncode} {bad.stderr!r}")
for planners in ("rrt,mdp", "policy,policy", ""):
    bad = subprocess.run([os.path.join(BIN, "pushgrasp-exec"), "bench", "--planner", planners], capture_output=True,
                         text=True, timeout=60)
    check(bad.returncode == 2 and bad.stderr.startswith("error:") and bad.stderr.count("\n") == 1 and
          "--planner" in bad.stderr, f"bad planner {planners!r}: {bad.returncode} {bad.stderr!r}")
# executor settings out of range: one line naming the file and the key, exit 2
with tempfile.TemporaryDirectory() as tmp:
    cfg = os.path.join(tmp, "config")
    shutil.copytree(os.path.join(SOURCE, "config"), cfg)
    original = open(os.path.join(cfg, "executor.yaml")).read()
    for key, value in (("search_retries", "-1"), ("plan_max_targets", "2000000"), ("max_replans", "lots")):
        lines = [f"  {key}: {value}" if line.strip().startswith(key + ":") else line for line in original.splitlines()]
        check(any(line == f"  {key}: {value}" for line in lines), f"{key} is not in config/executor.yaml")
        with open(os.path.join(cfg, "executor.yaml"), "w") as f:
            f.write("\n".join(lines) + "\n")
        bad = subprocess.run([os.path.join(BIN, "pushgrasp-exec"), "--config", os.path.join(cfg, "pushgrasp.yaml"),
                              "bench", "--runs", "1"], capture_output=True, text=True, timeout=60)
        check(bad.returncode == 2 and bad.stderr.startswith("error:") and bad.stderr.count("\n") == 1 and
              f"executor.{key}" in bad.stderr, f"{key}: {value}: {bad.returncode} {bad.stderr!r}")
print("exec bench: ok")

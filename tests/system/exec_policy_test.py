#!/usr/bin/env python3
"""pushgrasp-exec run --planner policy: the optimal policy followed state by state.

  exec_policy_test.py    (environment: PUSHGRASP_BIN_DIR, PUSHGRASP_TEST_DATA)

On the fixture's ubiquitous map and SSL model: case 1 in mixed mode with the policy solved in the
executor reaches the goal without a replan, its planned probability is the optimum that
pushgrasp-plan policy prints; the same with the .pgpolicy that pushgrasp-plan policy --out wrote,
and the same seed gives the same JSON. Then every bad use is one `error:` line and exit 2: a
policy of another goal, a truncated .pgpolicy, --policy without --planner policy, --no-replan
with the policy, an unknown planner.
"""
import json
import os
import subprocess
import tempfile

BIN = os.environ["PUSHGRASP_BIN_DIR"]
DATA = os.environ["PUSHGRASP_TEST_DATA"]
FILES = ["--map", os.path.join(DATA, "reach.pgmap"), "--model", os.path.join(DATA, "SSL.pgmodel")]
CASE1 = ["--start", "0.20,0.10,180:0:60", "--goal", "0.10,0.20,0:-90:0"]


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


def run(app, *args, ok=True):
    r = subprocess.run([os.path.join(BIN, app), *args], capture_output=True, text=True, timeout=600)
    if ok:
        check(r.returncode == 0, f"{app} {args}: exit {r.returncode}: {r.stderr[-2000:]}")
    return r


def refused(args, words):
    r = run("pushgrasp-exec", *args, ok=False)
    check(r.returncode == 2 and r.stderr.startswith("error: ") and r.stderr.count("\n") == 1 and words in r.stderr,
          f"{args}: expected one error line with '{words}', got {r.returncode} {r.stderr!r}")


with tempfile.TemporaryDirectory() as tmp:
    pol = os.path.join(tmp, "case1.pgpolicy")
    solved = json.loads(run("pushgrasp-plan", "policy", *FILES, "--goal", CASE1[3], "--start", CASE1[1], "--mode",
                            "mixed", "--out", pol, "--json").stdout)
    optimum = solved["success_probability"]
    check(0 < optimum <= 1, f"optimum {optimum}")

    here = run("pushgrasp-exec", "run", *CASE1, "--mode", "mixed", "--planner", "policy", *FILES, "--json").stdout
    r = json.loads(here)
    check(r["reached"] and r["replans"] == 0 and r["actions"] >= 1, f"policy run {r}")
    check(abs(r["planned_probability"] - optimum) < 1e-9, f"planned {r['planned_probability']}, optimum {optimum}")
    again = run("pushgrasp-exec", "run", *CASE1, "--mode", "mixed", "--planner", "policy", *FILES, "--json").stdout
    check(again == here, "same seed, another run")
    given = run("pushgrasp-exec", "run", *CASE1, "--mode", "mixed", "--planner", "policy", "--policy", pol, *FILES,
                "--json").stdout
    check(given == here, f"the .pgpolicy run differs from the solved one:\n{given}\n{here}")
    # the text output names the policy's requests
    text = run("pushgrasp-exec", "run", *CASE1, "--mode", "mixed", "--planner", "policy", *FILES).stdout
    check("asking the policy" in text and "replanning" not in text, text)

    # refusals
    refused(["run", "--start", CASE1[1], "--goal", "0.10,0.20,0", "--mode", "mixed", "--planner", "policy",
             "--policy", pol, *FILES], "the policy is for goal")
    refused(["run", *CASE1, "--mode", "push", "--planner", "policy", "--policy", pol, *FILES], "mode mixed")
    cut = os.path.join(tmp, "cut.pgpolicy")
    open(cut, "wb").write(open(pol, "rb").read()[:1000])
    refused(["run", *CASE1, "--mode", "mixed", "--planner", "policy", "--policy", cut, *FILES], "cut.pgpolicy")
    refused(["run", *CASE1, "--mode", "mixed", "--policy", pol, *FILES, "--local"], "--planner policy")
    refused(["run", *CASE1, "--mode", "mixed", "--planner", "policy", "--no-replan", *FILES], "--no-replan")
    refused(["run", *CASE1, "--planner", "mdp", *FILES, "--local"], "'mdp'")
    refused(["serve", "--planner", "astar"], "'astar'")
print("exec policy: ok")

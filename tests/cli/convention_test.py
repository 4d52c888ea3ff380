#!/usr/bin/env python3
"""One command-line convention (apps/common): global options before or after the subcommand,
an unknown subcommand named with the app's subcommands, strict numbers, every error one line
naming the flag (or file) its value came from, exit 2. No data files: plans on the ubiquitous
map with the kinematic model."""
import json
import os
import re
import subprocess
import sys

BIN = os.environ["PUSHGRASP_BIN_DIR"]
CASE1 = ["--ubiquitous", "--kinematic-model", "--start", "0.2,0.1,38", "--goal", "0.1,0.2,24"]
failures = []


def timeless(text):
    """A plan's text or JSON without its planning time (the one field that differs run to run)."""
    return re.sub(r'("time_ms": )[0-9.e+-]+|(time )[0-9.]+ ms', r"\1\2", text)


def run(app, *args):
    env = {k: v for k, v in os.environ.items() if k != "PUSHGRASP_CONFIG"}
    return subprocess.run([os.path.join(BIN, app), *args], capture_output=True, text=True, timeout=120, env=env)


def check(what, ok, r=None):
    if not ok:
        failures.append(what + ("" if r is None else f": exit {r.returncode}\nstdout: {r.stdout[-800:]}\nstderr: {r.stderr[-800:]}"))
    print(("ok   " if ok else "FAIL ") + what, flush=True)


def bad_input(what, r, *must_contain, absent=()):
    """Exit 2, one `error:` line on stderr holding every `must_contain` and none of `absent`."""
    lines = r.stderr.strip().splitlines()
    ok = (r.returncode == 2 and len(lines) == 1 and lines[0].startswith("error: ")
          and all(s in lines[0] for s in must_contain) and not any(s in lines[0] for s in absent))
    check(f"{what} -> {lines[0] if lines else '(nothing)'}", ok, r)


# an unknown subcommand, named, with the app's own subcommands
for app, subs in (("pushgrasp-plan", ("solve", "bench", "serve", "policy")),
                  ("pushgrasp-exec", ("serve", "run", "bench", "merge", "bench-learning")),
                  ("pushgrasp-learn", ("push", "grasp", "all", "info", "compare", "merge", "bench", "serve", "experience")),
                  ("pushgrasp-sim", ("serve", "bench"))):
    r = run(app, "frobnicate")
    bad_input(f"{app} frobnicate", r, "unknown subcommand 'frobnicate' (try: ", *subs)
    r = run(app, "--json", "frobnicate", "--seed", "3")
    bad_input(f"{app} --json frobnicate --seed 3", r, "unknown subcommand 'frobnicate'")

# global options on either side of the subcommand: the same command
before = run("pushgrasp-plan", "--json", "--seed", "3", "solve", *CASE1)
after = run("pushgrasp-plan", "solve", *CASE1, "--seed", "3", "--json")
mixed = run("pushgrasp-plan", "--seed", "3", "solve", *CASE1, "--json")
try:
    plan = json.loads(after.stdout)
except ValueError:
    plan = None
check("plan --json --seed 3 solve == solve --seed 3 --json == --seed 3 solve --json (a JSON plan)",
      before.returncode == after.returncode == mixed.returncode == 0 and plan is not None
      and timeless(before.stdout) == timeless(after.stdout) == timeless(mixed.stdout), after)
other = run("pushgrasp-plan", "solve", *CASE1, "--seed", "4", "--json")
check("plan solve --seed 4 is read (its own plan, also JSON)", other.returncode == 0 and other.stdout.startswith("{"), other)
quiet = run("pushgrasp-plan", "--quiet", "solve", *CASE1)
noprog = run("pushgrasp-plan", "solve", *CASE1, "--no-progress")
check("--quiet and --no-progress: one option, either side", quiet.returncode == noprog.returncode == 0
      and timeless(quiet.stdout) == timeless(noprog.stdout), noprog)
r = run("pushgrasp-exec", "bench", "--help")
check("exec bench --help names the global options", r.returncode == 0 and "--seed" in r.stdout and "--json" in r.stdout, r)

# strict numbers, named by their flag
bad_input("plan --seed -1 solve", run("pushgrasp-plan", "--seed", "-1", "solve", *CASE1), "--seed", "-1")
bad_input("plan solve --seed -1", run("pushgrasp-plan", "solve", *CASE1, "--seed", "-1"), "--seed", "-1")
bad_input("plan solve --seed 1.5", run("pushgrasp-plan", "solve", *CASE1, "--seed", "1.5"), "--seed")
bad_input("plan policy --threads -5", run("pushgrasp-plan", "policy", "--ubiquitous", "--kinematic-model",
                                          "--goal", "0.1,0.2,24", "--threads", "-5"), "--threads")
bad_input("learn push --threads -5", run("pushgrasp-learn", "push", "--class", "SSL", "--threads", "-5"), "--threads")
bad_input("learn --seed -1 push", run("pushgrasp-learn", "--seed", "-1", "push", "--class", "SSL"), "--seed")
bad_input("sim bench --seed -1", run("pushgrasp-sim", "bench", "--seed", "-1"), "--seed")
bad_input("exec bench --seed -1", run("pushgrasp-exec", "bench", "--seed", "-1"), "--seed", "-1")
bad_input("exec --seed -1 bench-learning", run("pushgrasp-exec", "--seed", "-1", "bench-learning"), "--seed")

# each error names where the value came from: the flag, or the file
bad_input("plan solve --rule best", run("pushgrasp-plan", "solve", *CASE1, "--rule", "best"),
          "--rule 'best'", "paper", absent=("planner.rule",))
bad_input("plan solve --set rule=best", run("pushgrasp-plan", "solve", *CASE1, "--set", "rule=best"),
          "--set 'rule=best'", absent=("planner.rule",))
bad_input("plan solve --mode sideways", run("pushgrasp-plan", "solve", *CASE1, "--mode", "sideways"), "--mode 'sideways'")
bad_input("plan solve --start 0.2,0.1", run("pushgrasp-plan", "solve", "--ubiquitous", "--kinematic-model",
                                            "--start", "0.2,0.1", "--goal", "0.1,0.2,24"), "--start '0.2,0.1'")
bad_input("plan --config missing.yaml solve", run("pushgrasp-plan", "--config", "/nonexistent/pushgrasp.yaml", "solve", *CASE1),
          "/nonexistent/pushgrasp.yaml")
bad_input("exec run --rule best", run("pushgrasp-exec", "run", "--start", "0.2,0.1,38", "--goal", "0.1,0.2,24",
                                      "--local", "--rule", "best"), "--rule 'best'")
bad_input("exec run --goal 0.1,0.2", run("pushgrasp-exec", "run", "--start", "0.2,0.1,38", "--goal", "0.1,0.2", "--local"),
          "--goal '0.1,0.2'")

print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)

#!/usr/bin/env python3
"""One command-line convention (apps/common) in every app: global options before or after the
subcommand, an unknown subcommand named with the app's subcommands, strict numbers, every error
one line naming the flag (or file and key) its value came from, exit 2. No data files: plans on
the ubiquitous map with the kinematic model; the few files pushgrasp-reach and pushgrasp-report
read are made here."""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

BIN = os.environ["PUSHGRASP_BIN_DIR"]
CASE1 = ["--ubiquitous", "--kinematic-model", "--start", "0.2,0.1,38", "--goal", "0.1,0.2,24"]
failures = []


def timeless(text):
    """A plan's text or JSON without its planning time (the one field that differs run to run)."""
    return re.sub(r'("time_ms": )[0-9.e+-]+|(time )[0-9.]+ ms', r"\1\2", text)


def run(app, *args, **extra_env):
    env = {k: v for k, v in os.environ.items() if k != "PUSHGRASP_CONFIG"}
    env.update(extra_env)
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
                  ("pushgrasp-sim", ("serve", "bench")),
                  ("pushgrasp-reach", ("build", "merge", "info", "fk", "ik", "bench-ik", "bench-build", "verify", "robot")),
                  ("pushgrasp-report", ("plan", "run", "watch", "map", "robot", "model", "learning", "policy"))):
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
# a bad object, engine, world, shard or mode: named by its flag
bad_input("plan solve --object XYZ", run("pushgrasp-plan", "solve", *CASE1, "--object", "XYZ"), "--object 'XYZ'")
bad_input("exec run --object XYZ", run("pushgrasp-exec", "run", "--start", "0.2,0.1,38", "--goal", "0.1,0.2,24", "--local",
                                       "--object", "XYZ"), "--object 'XYZ'")
bad_input("exec --engine foo run", run("pushgrasp-exec", "--engine", "foo", "run", "--start", "0.2,0.1,38", "--goal",
                                       "0.1,0.2,24", "--local"), "--engine 'foo'")
bad_input("exec --world moon run", run("pushgrasp-exec", "--world", "moon", "run", "--start", "0.2,0.1,38", "--goal",
                                       "0.1,0.2,24", "--local"), "--world 'moon'")
bad_input("exec bench --shard 3/2", run("pushgrasp-exec", "bench", "--shard", "3/2"), "--shard '3/2'")
bad_input("exec bench --mode sideways", run("pushgrasp-exec", "bench", "--mode", "sideways"), "--mode 'sideways'")
bad_input("learn push --class XYZ", run("pushgrasp-learn", "push", "--class", "XYZ"), "--class 'XYZ'")
bad_input("learn push --shard 5/2", run("pushgrasp-learn", "push", "--class", "SSL", "--shard", "5/2"), "--shard '5/2'")
bad_input("learn --engine foo push", run("pushgrasp-learn", "--engine", "foo", "push", "--class", "SSL"), "--engine 'foo'")
bad_input("sim bench --object XYZ", run("pushgrasp-sim", "bench", "--object", "XYZ"), "--object 'XYZ'")

# an invalid start or goal is bad input, named by its flag
bad_input("plan solve --goal off the table", run("pushgrasp-plan", "solve", "--ubiquitous", "--kinematic-model",
                                                 "--start", "0.2,0.1,38", "--goal", "0.1,0.9,24"),
          "--goal '0.1,0.9,24'", "invalid goal")
bad_input("plan policy --goal off the table", run("pushgrasp-plan", "policy", "--ubiquitous", "--kinematic-model",
                                                  "--goal", "0.9,0.2,24"), "--goal '0.9,0.2,24'", "invalid goal")
bad_input("exec run --start off the table", run("pushgrasp-exec", "run", "--start", "0.5,0.1,38", "--goal", "0.1,0.2,24",
                                                "--local"), "--start '0.5,0.1,38'", "off the")
bad_input("exec run --rule best", run("pushgrasp-exec", "run", "--start", "0.2,0.1,38", "--goal", "0.1,0.2,24",
                                      "--local", "--rule", "best"), "--rule 'best'")
bad_input("exec run --goal 0.1,0.2", run("pushgrasp-exec", "run", "--start", "0.2,0.1,38", "--goal", "0.1,0.2", "--local"),
          "--goal '0.1,0.2'")

# pushgrasp-reach and pushgrasp-report: the same convention
tmp = tempfile.mkdtemp(prefix="pushgrasp-convention-")
JOINTS = ["--joints", "0,0,0,-0.5,0.5,0,1,0,0,0"]
IK = ["--position", "-0.35,0.21,0.05", "--rpy", "1.34,-1.28,-1.56"]  # the fk example's tool pose
before = run("pushgrasp-reach", "--json", "fk", *JOINTS)
after = run("pushgrasp-reach", "fk", *JOINTS, "--json")
check("reach --json fk == fk --json (JSON)", before.returncode == after.returncode == 0
      and before.stdout == after.stdout and before.stdout.startswith("{"), after)
def joints(r):
    try:
        return json.loads(r.stdout)["joints"]
    except (ValueError, KeyError):
        return None
a3 = run("pushgrasp-reach", "--seed", "3", "--json", "ik", *IK, "--initial", "1,0,0,0,0,0,0,0,0,0")
b3 = run("pushgrasp-reach", "ik", *IK, "--initial", "1,0,0,0,0,0,0,0,0,0", "--json", "--seed", "3")
check("reach --seed 3 --json ik == ik --json --seed 3 (the same joints)", a3.returncode == b3.returncode == 0
      and joints(a3) is not None and joints(a3) == joints(b3), b3)
ubiq = os.path.join(tmp, "all.pgmap")
q1 = run("pushgrasp-reach", "--quiet", "build", "--ubiquitous", "--out", ubiq, "--json")
q2 = run("pushgrasp-reach", "build", "--ubiquitous", "--out", os.path.join(tmp, "all2.pgmap"), "--no-progress")
check("reach --quiet build --json and build --no-progress (one option, either side)",
      q1.returncode == q2.returncode == 0 and q1.stdout.startswith("{") and os.path.exists(ubiq), q1)
i1 = run("pushgrasp-reach", "--json", "info", ubiq)
i2 = run("pushgrasp-reach", "info", ubiq, "--json")
check("reach --json info FILE == info FILE --json", i1.returncode == 0 and i1.stdout == i2.stdout
      and i1.stdout.startswith("{"), i2)
bad_input("reach build --threads -5", run("pushgrasp-reach", "build", "--ubiquitous", "--out", ubiq, "--threads", "-5"),
          "--threads", "-5", absent=("threads: threads",))
bad_input("reach verify --threads 0", run("pushgrasp-reach", "verify", ubiq, "--threads", "0"), "--threads", "'0'")
bad_input("reach bench-build --threads 2.5", run("pushgrasp-reach", "bench-build", "--threads", "2.5"), "--threads")
bad_input("reach --seed -1 fk", run("pushgrasp-reach", "--seed", "-1", "fk", *JOINTS), "--seed", "-1")
bad_input("reach ik --seed -1", run("pushgrasp-reach", "ik", *IK, "--seed", "-1"), "--seed", "-1")
bad_input("reach bench-ik --samples -5", run("pushgrasp-reach", "bench-ik", "--samples", "-5"), "--samples", "-5")
bad_input("reach verify --restarts -1", run("pushgrasp-reach", "verify", ubiq, "--restarts", "-1"), "--restarts")
bad_input("reach ik --position 0.1,0.2", run("pushgrasp-reach", "ik", "--position", "0.1,0.2", "--rpy", "0,0,0"),
          "--position", "0.1,0.2")
bad_input("reach build --shard 3/2", run("pushgrasp-reach", "build", "--shard", "3/2", "--out", ubiq), "--shard '3/2'")
bad_input("reach --config missing.yaml robot", run("pushgrasp-reach", "--config", "/nonexistent/pushgrasp.yaml", "robot"),
          "/nonexistent/pushgrasp.yaml")
# a bad value in a config file: named by its file and key
cfg = os.path.join(tmp, "config")
shutil.copytree(os.path.join(os.environ["PUSHGRASP_SOURCE_DIR"], "config"), cfg)
robot_yaml = os.path.join(cfg, "robot.yaml")
with open(robot_yaml, encoding="utf-8") as f:
    text = f.read()
with open(robot_yaml, "w", encoding="utf-8") as f:
    f.write(re.sub(r"(?m)^(    seed: )1\b", r"\g<1>-3", text, count=1))
venv = os.path.join(os.environ["PUSHGRASP_SOURCE_DIR"], ".venv")
bad_input("reach robot, robot.yaml reach.seed: -3", run("pushgrasp-reach", "robot", "--config", os.path.join(cfg, "pushgrasp.yaml"),
                                                        PUSHGRASP_VENV=venv), robot_yaml, "robot.reach.seed", "-3")

plan = os.path.join(tmp, "case1.pgplan")
r = run("pushgrasp-plan", "solve", *CASE1, "--out", plan)
check("plan solve --out case1.pgplan (for report)", r.returncode == 0 and os.path.exists(plan), r)
p1 = run("pushgrasp-report", "--json", "plan", plan, "--out", os.path.join(tmp, "p1"))
p2 = run("pushgrasp-report", "plan", plan, "--out", os.path.join(tmp, "p2"), "--json")
check("report --json plan FILE == plan FILE --json (files written, the same bytes)",
      p1.returncode == p2.returncode == 0 and '"files"' in p1.stdout
      and p1.stdout.replace(os.path.join(tmp, "p1"), os.path.join(tmp, "p2")) == p2.stdout
      and open(os.path.join(tmp, "p1", "plan_0.png"), "rb").read() == open(os.path.join(tmp, "p2", "plan_0.png"), "rb").read(), p2)
m1 = run("pushgrasp-report", "map", ubiq, "--out", os.path.join(tmp, "m1"), "--json", "--config",
         os.path.join(cfg, "pushgrasp.yaml"))
check("report map FILE --json --config (globals after the subcommand)", m1.returncode == 0 and '"files"' in m1.stdout, m1)
bad_input("report plan --plan FILE (one name: the positional FILE)", run("pushgrasp-report", "plan", "--plan", plan, "--out", tmp),
          "--plan")
bad_input("report --seed -1 plan --arm", run("pushgrasp-report", "--seed", "-1", "plan", plan, "--arm", "--out", tmp), "--seed", "-1")
bad_input("report robot --seed 1.5", run("pushgrasp-report", "robot", "--at", "0.15,0.10,0.05,18", "--out", tmp, "--seed", "1.5"),
          "--seed", "1.5")
bad_input("report map --level -1", run("pushgrasp-report", "map", ubiq, "--level", "-1", "--out", tmp), "--level")
bad_input("report model --row 36", run("pushgrasp-report", "model", plan, "--row", "36", "--out", tmp), "--row")
bad_input("report --config missing.yaml plan", run("pushgrasp-report", "plan", plan, "--out", tmp, "--config",
                                                   "/nonexistent/pushgrasp.yaml"), "/nonexistent/pushgrasp.yaml")
shutil.rmtree(tmp, ignore_errors=True)

print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)

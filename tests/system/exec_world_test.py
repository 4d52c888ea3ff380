#!/usr/bin/env python3
"""pushgrasp-exec's worlds with an arm: `arm` (in this process) and `lcm` (pushgrasp-sim, a real
process over real LCM on a private port, ttl=0).

  exec_world_test.py CASE     CASE: same, same_ode, dead, silent
                              (environment: PUSHGRASP_BIN_DIR, PUSHGRASP_TEST_DATA, PUSHGRASP_PYTHON_TYPES)

same:   one task (mixed, our rule, a seed) executed with --world arm and with --world lcm against
        pushgrasp-sim --rate max gives the same result: reached, actions, replans, final pose.
same_ode: the same in ODE (pushgrasp-exec --engine ode, pushgrasp-sim --engine ode); then a task
        in Bullet over LCM against that ODE sim ends failed with the reason (the engines differ).
dead:   --world lcm with no pushgrasp-sim: the task ends failed (exit 1) with the reason.
silent: pushgrasp-sim stops answering (SIGSTOP) in the middle of the task: the task ends failed
        (exit 1) with the reason, within the timeout.
"""
import json
import os
import random
import signal
import subprocess
import sys
import time

BIN = os.environ["PUSHGRASP_BIN_DIR"]
DATA = os.environ["PUSHGRASP_TEST_DATA"]
sys.path.insert(0, os.environ["PUSHGRASP_PYTHON_TYPES"])
import lcm  # noqa: E402
import pushgrasp  # noqa: E402

PORT = 7600 + (os.getpid() * 7 + random.randrange(100)) % 100
URL = f"udpm://239.255.76.67:{PORT}?ttl=0"
TASK = ["--start", "0.10,0.15,90:0:0", "--goal", "0.16,0.15,90:0:0", "--mode", "mixed", "--rule", "ours",
        "--seed", "5", "--local", "--map", os.path.join(DATA, "reach.pgmap"), "--model", os.path.join(DATA, "SSL.pgmodel"),
        "--json"]


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


def run_exec(world, timeout=600, engine="bullet"):
    r = subprocess.run([f"{BIN}/pushgrasp-exec", "--world", world, "--engine", engine, "--lcm-url", URL, "run"] + TASK,
                       capture_output=True, text=True, timeout=timeout)
    check(r.returncode in (0, 1), f"{world}: exit {r.returncode}: {r.stderr[-2000:]}")
    return r.returncode, json.loads(r.stdout)


def start_sim(engine="bullet"):
    proc = subprocess.Popen([f"{BIN}/pushgrasp-sim", "serve", "--engine", engine, "--lcm-url", URL, "--rate", "max"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    lc = lcm.LCM(URL)
    seen = []
    lc.subscribe("PUSHGRASP_ARM_STATE", lambda c, d: seen.append(1))
    deadline = time.time() + 120
    while not seen and time.time() < deadline:
        lc.handle_timeout(100)
    check(seen, "pushgrasp-sim sent no ARM_STATE within 120 s")
    return proc, lc


def stop_sim(proc):
    proc.send_signal(signal.SIGCONT)
    proc.send_signal(signal.SIGTERM)
    check(proc.wait(timeout=30) == 0, "pushgrasp-sim did not stop cleanly")


case = sys.argv[1]
if case in ("same", "same_ode"):
    engine = "ode" if case == "same_ode" else "bullet"
    code_arm, arm = run_exec("arm", engine=engine)
    proc, _ = start_sim(engine)
    try:
        code_lcm, over = run_exec("lcm", engine=engine)
        if engine == "ode":
            code, other = run_exec("lcm", timeout=120)  # a Bullet task against the ODE sim
            check(code == 1 and other["actions"] == 0 and "pushgrasp-sim runs ode, the task asks for bullet" in other["message"],
                  f"engines differ: {other}")
    finally:
        stop_sim(proc)
    print("arm:", arm, "\nlcm:", over)
    check(arm["actions"] >= 1, f"no action executed: {arm}")
    for key in ("reached", "actions", "replans", "final", "distance"):
        check(arm[key] == over[key], f"{key}: arm {arm[key]!r}, lcm {over[key]!r}")
    check(arm["message"].replace("the arm world", "the lcm world") == over["message"],
          f"messages: {arm['message']!r} / {over['message']!r}")
    check(code_arm == code_lcm, "exit codes differ")
elif case == "dead":
    t0 = time.time()
    code, r = run_exec("lcm", timeout=120)
    check(code == 1 and not r["reached"], f"dead sim: {r}")
    check(r["message"].startswith("the lcm world: pushgrasp-sim silent") and "PUSHGRASP_ARM_STATE" in r["message"],
          f"reason: {r['message']!r}")
    check(r["actions"] == 0, f"actions without a world: {r}")
    check(time.time() - t0 < 60, "took too long to give up")
elif case == "silent":
    proc, lc = start_sim()
    commands = []
    lc.subscribe("PUSHGRASP_ARM_COMMAND", lambda c, d: commands.append(1))
    try:
        ex = subprocess.Popen([f"{BIN}/pushgrasp-exec", "--world", "lcm", "--lcm-url", URL, "run"] + TASK,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 300
        while not commands and time.time() < deadline and ex.poll() is None:
            lc.handle_timeout(50)
        check(commands, "the executor sent no ARM_COMMAND")
        proc.send_signal(signal.SIGSTOP)  # the sim hangs: no state any more
        out, err = ex.communicate(timeout=120)
        check(ex.returncode == 1, f"exit {ex.returncode}: {err[-2000:]}")
        r = json.loads(out)
        check(not r["reached"] and "pushgrasp-sim silent" in r["message"], f"reason: {r['message']!r}")
    finally:
        stop_sim(proc)
else:
    raise SystemExit(f"unknown case {case}")
print("ok")

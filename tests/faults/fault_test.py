#!/usr/bin/env python3
"""Fault tests with real processes over real LCM (issue 8): what each service does when another
dies, stalls, is flooded, or serves two tasks at once. Uses tests/system's System harness.

  fault_test.py CASE      CASE: kill_plan, kill_learn, kill_exec, slow_plan, burst, two_tasks,
                          two_executors, task_flood

Each case exits 0 on success and prints one line "fault CASE: survived (...)".
"""
import os
import select
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.environ["PUSHGRASP_SOURCE_DIR"], "tests", "system"))
import system_test as st  # noqa: E402
from system_test import System, check, run_task, task_msg, BIN, MODEL  # noqa: E402

pushgrasp = st.pushgrasp
lcm = st.lcm

START, GOAL = (0.20, 0.10, 38), (0.10, 0.20, 60)


def statuses_of(s, task_id):
    got = []

    def on(_c, d):
        try:
            x = pushgrasp.exec_status_t.decode(d)
        except ValueError:
            return
        if x.task_id == task_id:
            got.append(x)

    return got, s.lc.subscribe("PUSHGRASP_EXEC_STATUS", on)


def drain(s, seconds):
    """Handles every message that arrives within `seconds` (System.handle takes one per call)."""
    rd, _, _ = select.select([s.lc.fileno()], [], [], seconds)
    while rd:
        s.lc.handle()
        rd, _, _ = select.select([s.lc.fileno()], [], [], 0)


def wait_for(s, seconds, cond):
    deadline = time.time() + seconds
    while time.time() < deadline and not cond():
        drain(s, 0.1)
    return cond()


def model_readable(path):
    """The learner's saved model: a complete LCM log whose event is a whole transition_model_t."""
    r = subprocess.run([f"{BIN}/pushgrasp-learn", "info", path], capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, f"{path} is not a readable model: {r.stderr.strip()}")
    events = list(lcm.EventLog(path, "r"))
    check(len(events) == 1, f"{path} holds {len(events)} events")
    pushgrasp.transition_model_t.decode(events[0].data)


def experience_readable(s, path):
    """The executor's experience file: every event decodes, and pushgrasp-learn rebuilds from it."""
    n = 0
    for ev in lcm.EventLog(path, "r"):
        pushgrasp.action_outcome_t.decode(ev.data)
        n += 1
    out = os.path.join(s.dir, "rebuilt.pgmodel")
    r = subprocess.run([f"{BIN}/pushgrasp-learn", "experience", path, "--model", MODEL, "--out", out],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, f"experience file not usable: {r.stderr.strip()}")
    check(f"{n} outcomes learned" in r.stdout, f"experience rebuild: {r.stdout.strip()} (file has {n})")
    model_readable(out)
    return n


def kill_during_task(s, victim, task_id):
    """Starts all three services, kills `victim` with SIGKILL once the task executes, restarts it."""
    s.config = s.make_config(plan_timeout_s=2, plan_retries=10)
    start = {"plan": s.plan, "learn": s.learn, "exec": s.exec}
    for f in start.values():
        f()
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec", "pushgrasp-learn")
    got, sub = statuses_of(s, task_id)
    t = task_msg(task_id, START, GOAL)
    s.lc.publish("PUSHGRASP_TASK", t.encode())
    # kill while the task is under way: the planner once it was asked, the others once executing
    phase = "planning" if victim == "plan" else "executing"
    check(wait_for(s, 60, lambda: any(x.state == phase for x in got)), f"task never reached {phase}")
    if victim == "learn":  # let at least one outcome reach the learner so that it saved a model
        wait_for(s, 30, lambda: os.path.exists(os.path.join(s.dir, "models", "SSL.pgmodel")))
    p = s.procs[victim]
    p.send_signal(signal.SIGKILL)
    p.wait(timeout=10)
    time.sleep(0.5)
    start[victim]()  # restart
    s.wait_beats(f"pushgrasp-{victim}")
    s.lc.unsubscribe(sub)
    if victim == "exec":
        # the task died with the executor: the client sends it again (same id), the new one runs it
        end, _ = run_task(s, t, seconds=120)
    else:
        got2, sub2 = statuses_of(s, task_id)
        done = lambda: [x for x in got + got2 if x.state in ("reached", "failed")]  # noqa: E731
        check(wait_for(s, 120, lambda: bool(done())), f"task {task_id} did not end after {victim} restarted")
        s.lc.unsubscribe(sub2)
        end = done()[0]
    check(end.state in ("reached", "failed") and end.message, f"unclear end: {end.state} '{end.message}'")
    time.sleep(1.0)
    models = os.path.join(s.dir, "models", "SSL.pgmodel")
    if os.path.exists(models):
        model_readable(models)
    elif victim == "learn":
        raise AssertionError("the learner saved no model before it was killed")
    n = experience_readable(s, os.path.join(s.dir, "experience.lcmlog"))
    return f"task {task_id} {end.state} after kill -9 of pushgrasp-{victim}; {n} outcomes readable"


def case_kill_plan(s):
    return kill_during_task(s, "plan", 31)


def case_kill_learn(s):
    return kill_during_task(s, "learn", 32)


def case_kill_exec(s):
    return kill_during_task(s, "exec", 33)


def case_slow_plan(s):
    """SIGSTOP the planner for longer than the executor's plan timeout, then SIGCONT."""
    s.config = s.make_config(plan_timeout_s=1.5, plan_retries=4)
    plan = s.plan()
    s.exec()
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec")
    plan.send_signal(signal.SIGSTOP)
    got, sub = statuses_of(s, 34)
    t = task_msg(34, START, GOAL)
    s.lc.publish("PUSHGRASP_TASK", t.encode())
    stopped = time.time()
    retried = lambda: any("retrying" in x.message for x in got)  # noqa: E731
    check(wait_for(s, 10, retried), f"no retry reported: {[x.message for x in got]}")
    plan.send_signal(signal.SIGCONT)
    check(wait_for(s, 90, lambda: any(x.state in ("reached", "failed") for x in got)), "task did not end")
    s.lc.unsubscribe(sub)
    end = [x for x in got if x.state in ("reached", "failed")][0]
    check(end.state == "reached", f"after SIGCONT the task did not finish: {end.message}")
    return f"planner stopped {time.time() - stopped:.0f} s in all; executor retried and the task was reached"


def rss_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise AssertionError("no VmRSS")


def burst(s, first, count, goal, time_limit, per_ms):
    """Sends `count` plan requests (ids first..) at `per_ms` per millisecond; returns answers, order."""
    base = task_msg(0, START, GOAL)
    req = pushgrasp.plan_request_t()
    req.object = base.object
    req.start.x, req.start.y, req.start.ori = 0.15, 0.15, 0
    req.goal.x, req.goal.y, req.goal.ori = goal
    req.mode, req.rule = "push", "paper"
    req.time_limit = time_limit
    req.max_targets = 1000000
    answers, order = {}, []

    def on(_c, d):
        p = pushgrasp.plan_t.decode(d)
        if first <= p.request_id < first + count:
            answers.setdefault(p.request_id, p)
            order.append(p.request_id)

    sub = s.lc.subscribe("PUSHGRASP_PLAN", on)
    ids = list(range(first, first + count))
    for rid in ids:
        req.request_id = rid
        req.seed = rid
        s.lc.publish("PUSHGRASP_PLAN_REQUEST", req.encode())
        if rid % 10 == 9:
            drain(s, 0.01 / per_ms)
    wait_for(s, 10, lambda: len(answers) >= len(ids))
    first_pass = list(order)
    lost = len(ids) - len(answers)
    # UDP may drop part of a burst when the machine is loaded: resend what is unanswered, as the
    # executor does (plan_retries)
    for _ in range(3):
        missing = [r for r in ids if r not in answers]
        if not missing:
            break
        for rid in missing:
            req.request_id = rid
            req.seed = rid
            s.lc.publish("PUSHGRASP_PLAN_REQUEST", req.encode())
            drain(s, 0.002)
        wait_for(s, 10, lambda: len(answers) >= len(ids))
    s.lc.unsubscribe(sub)
    missing = [r for r in ids if r not in answers]
    check(not missing, f"{len(missing)} of {count} requests unanswered after resends (first {missing[:5]})")
    bad = [p for p in answers.values() if p.status in (pushgrasp.plan_t.FAILED, pushgrasp.plan_t.INVALID_START, pushgrasp.plan_t.INVALID_GOAL) and not p.reason]
    check(not bad, f"{len(bad)} refusals without a reason")
    served = [r for r in first_pass if not answers[r].reason.startswith("planner busy")]
    check(served == sorted(served), "answers out of order")
    busy = sum(1 for p in answers.values() if p.reason.startswith("planner busy"))
    return answers, busy, lost


def case_burst(s):
    """A burst of 1000 plan requests at ~1000/s: every one answered, in order, or refused with a
    reason; the planner's memory stays bounded. (Its queue refuses beyond 1000 waiting with
    "planner busy"; over udpm on this machine the socket buffer drops a faster burst before the
    queue fills, which the executor's resend covers.)"""
    plan = s.plan()
    s.wait_beats("pushgrasp-plan")
    time.sleep(0.5)
    before = rss_kb(plan.pid)
    answers, busy, lost = burst(s, 500000, 1000, (0.13, 0.15, 0), 0.05, 1)
    after = rss_kb(plan.pid)
    check(after - before < 100 * 1024, f"planner RSS grew {before} -> {after} kB")
    check(plan.poll() is None, "planner died")
    solved = sum(1 for p in answers.values() if p.status in (pushgrasp.plan_t.SOLVED, pushgrasp.plan_t.APPROXIMATE))
    return (f"1000/1000 answered in order ({solved} solved, {busy} refused 'planner busy', "
            f"{lost} lost by UDP in the burst and answered when resent); "
            f"VmRSS {before // 1024} -> {after // 1024} MB")


def case_two_tasks(s):
    """Two tasks with different ids at once: both end, each with its own status stream."""
    s.plan()
    s.exec()
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec")
    a, sub_a = statuses_of(s, 41)
    b, sub_b = statuses_of(s, 42)
    s.lc.publish("PUSHGRASP_TASK", task_msg(41, START, GOAL).encode())
    s.lc.publish("PUSHGRASP_TASK", task_msg(42, (0.15, 0.15, 0), (0.12, 0.15, 0), seed=2).encode())
    ended = lambda g: any(x.state in ("reached", "failed") for x in g)  # noqa: E731
    check(wait_for(s, 150, lambda: ended(a) and ended(b)),
          f"not both ended: 41 {[x.state for x in a][-3:]}, 42 {[x.state for x in b][-3:]}")
    ea = [x for x in a if x.state in ("reached", "failed")][0]
    eb = [x for x in b if x.state in ("reached", "failed")][0]
    check(ea.message and eb.message, "an end without a message")
    return f"task 41 {ea.state}, task 42 {eb.state}"


def case_two_executors(s):
    """Two executors on one bus, one task sent twice: exactly one runs it, the other reports
    "taken by ..." (issue 19: one executor per task id)."""
    s.plan()
    s.exec()
    s.start("exec2", f"{BIN}/pushgrasp-exec", "--config", s.config, "serve", "--no-arm",
            "--experience", os.path.join(s.dir, "experience2.lcmlog"))
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec")
    time.sleep(1.0)  # both executors subscribed
    got, _ = statuses_of(s, 51)
    s.lc.publish("PUSHGRASP_TASK", task_msg(51, START, GOAL).encode())
    time.sleep(0.05)
    s.lc.publish("PUSHGRASP_TASK", task_msg(51, START, GOAL).encode())  # a client's resend
    ended = lambda: any(x.state in ("reached", "failed") for x in got)  # noqa: E731
    check(wait_for(s, 150, ended), f"task did not end: {[x.state for x in got][-3:]}")
    drain(s, 1.0)
    runners = {x.executor for x in got if x.state in ("accepted", "planning", "executing", "reached", "failed")}
    check(len(runners) == 1, f"task 51 run by {sorted(runners)}")
    taken = [x for x in got if x.state == "taken"]
    check(taken, f"no executor reported the task as taken: {[(x.state, x.executor) for x in got][:6]}")
    winner = next(iter(runners))
    check(all(x.message == f"taken by {winner}" and x.executor != winner for x in taken),
          f"taken messages: {[(x.executor, x.message) for x in taken]}")
    return f"run by one executor, the other said '{taken[0].message}'"


def case_task_flood(s):
    """Tasks far beyond the queue cap while the executor waits on a silent planner: the excess is
    refused at once with "executor busy", and the executor's memory stays flat."""
    s.make_config(plan_timeout_s=20, plan_retries=1)
    exe = s.exec()  # no planner: the first task waits for a plan
    s.wait_beats("pushgrasp-exec")
    got = []

    def on(_c, d):
        try:
            got.append(pushgrasp.exec_status_t.decode(d))
        except ValueError:
            pass

    s.lc.subscribe("PUSHGRASP_EXEC_STATUS", on)
    before = rss_kb(exe.pid)
    # in batches of 10, each answered (queued or refused) before the next: a loaded executor that
    # reads slower than a burst arrives would lose the rest in the kernel's socket buffer, and the
    # queue would never fill
    for k in range(400):
        t = task_msg(1000 + k, START, GOAL)
        t.object.name = "n" * 200
        s.lc.publish("PUSHGRASP_TASK", t.encode())
        if k % 10 == 9:
            wait_for(s, 5.0, lambda: len({x.task_id for x in got}) >= k + 1)
    drain(s, 3.0)
    busy = [x for x in got if x.state == "failed" and x.message.startswith("executor busy")]
    after = rss_kb(exe.pid)
    check(busy, f"no task was refused as busy ({len(got)} statuses)")
    check(after - before < 50 * 1024, f"VmRSS {before // 1024} -> {after // 1024} MB")
    return f"{len(busy)} of 400 refused as busy; VmRSS {before // 1024} -> {after // 1024} MB"


CASES = {n[5:]: f for n, f in globals().items() if n.startswith("case_")}

if __name__ == "__main__":
    name = sys.argv[1]
    s = System("fault-" + name)
    t0 = time.time()
    try:
        what = CASES[name](s)
        s.stop()
    except BaseException:
        s.dump()
        for p in s.procs.values():
            if p.poll() is None:
                if p.returncode is None:
                    try:
                        p.send_signal(signal.SIGCONT)
                    except OSError:
                        pass
                p.kill()
        raise
    print(f"fault {name}: survived ({what}; {time.time() - t0:.1f} s)")

#!/usr/bin/env python3
"""Integration tests of the whole system: real processes over real LCM (udpm, ttl=0, a private
port per test), driven from Python with the generated types and PyPI's lcm.

  system_test.py CASE          CASE: task, learning, experience, unsaved, replay, kill, garbage, silent,
                               client, objects, watch, watch_burst, policy

Each case starts the services it needs, checks what it must, stops them and exits 0 on success.
Maps and models come from the fixture directory ($PUSHGRASP_TEST_DATA) made by the setup test.
"""
import os
import random
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.environ["PUSHGRASP_SOURCE_DIR"]
BIN = os.environ["PUSHGRASP_BIN_DIR"]
DATA = os.environ["PUSHGRASP_TEST_DATA"]
sys.path.insert(0, os.environ["PUSHGRASP_PYTHON_TYPES"])
import lcm  # noqa: E402
import pushgrasp  # noqa: E402

MAP = os.path.join(DATA, "reach.pgmap")
MODEL = os.path.join(DATA, "SSL.pgmodel")
CASE1 = ("0.20,0.10,180:0:60", "0.10,0.20,0:-90:0")
CLIENT = os.path.join(ROOT, "tools", "python", "pushgrasp_client.py")


class System:
    """Starts services on a private port; stops them (and checks they stop cleanly) at the end."""

    def __init__(self, name):
        self.port = 7800 + (os.getpid() * 7 + random.randrange(1000)) % 1000
        self.url = f"udpm://239.255.76.67:{self.port}?ttl=0"
        self.dir = tempfile.mkdtemp(prefix=f"pushgrasp-{name}-")
        self.procs = {}
        self.env = dict(os.environ, PUSHGRASP_LCM_URL=self.url)
        self.lc = lcm.LCM(self.url)
        self.config = self.make_config()

    def make_config(self, **executor):
        """A copy of config/ with executor settings overridden."""
        cdir = os.path.join(self.dir, "config")
        if not os.path.isdir(cdir):
            shutil.copytree(os.path.join(ROOT, "config"), cdir)
        lines = ["executor:\n"] + [f"  {k}: {v}\n" for k, v in executor.items()]
        if executor:
            with open(os.path.join(cdir, "executor.yaml"), "w") as f:
                f.writelines(lines)
        return os.path.join(cdir, "pushgrasp.yaml")

    def start(self, name, *args):
        log = open(os.path.join(self.dir, f"{name}.log"), "a")
        p = subprocess.Popen(list(args), env=self.env, stdout=log, stderr=subprocess.STDOUT)
        self.procs[name] = p
        return p

    def plan(self):
        return self.start("plan", f"{BIN}/pushgrasp-plan", "serve", "--config", self.config, "--map", MAP,
                          "--model", MODEL)

    def exec(self, *extra):
        return self.start("exec", f"{BIN}/pushgrasp-exec", "--config", self.config, "serve", "--no-arm",
                          "--experience", os.path.join(self.dir, "experience.lcmlog"), *extra)

    def learn(self):
        return self.start("learn", f"{BIN}/pushgrasp-learn", "serve", "--config", self.config, "--model", MODEL,
                          "--out-dir", os.path.join(self.dir, "models"))

    def logger(self, path):
        return self.start("logger", "lcm-logger", f"--lcm-url={self.url}", "--quiet", "-f", path)

    def log(self, name):
        try:
            with open(os.path.join(self.dir, f"{name}.log")) as f:
                return f.read()
        except OSError:
            return ""

    def handle(self, seconds):
        rd, _, _ = select.select([self.lc.fileno()], [], [], seconds)
        if rd:
            self.lc.handle()

    def collect(self, channel, cls, seconds, until=None, send=None):
        """Messages on `channel` for `seconds` (or until `until(got)`); `send()` is called once
        subscribed, so that an answer faster than this process cannot arrive unheard."""
        got = []

        def on(_c, data):
            try:
                got.append(cls.decode(data))
            except ValueError:
                pass

        sub = self.lc.subscribe(channel, on)
        if send:
            send()
        deadline = time.time() + seconds
        while time.time() < deadline and not (until and until(got)):
            self.handle(0.1)
        self.lc.unsubscribe(sub)
        return got

    def wait_beats(self, *names, seconds=30):
        beats = self.collect("PUSHGRASP_HEARTBEAT", pushgrasp.heartbeat_t, seconds,
                             until=lambda g: all(n in {b.process for b in g} for n in names))
        seen = {b.process for b in beats}
        missing = [n for n in names if n not in seen]
        check(not missing, f"no heartbeat from {missing}")
        return beats

    def client(self, *args, timeout=240):
        r = subprocess.run([sys.executable, CLIENT, "--lcm-url", self.url, *args], env=self.env,
                           capture_output=True, text=True, timeout=timeout)
        return r

    def stop(self):
        for name, p in self.procs.items():
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for name, p in self.procs.items():
            try:
                rc = p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                raise AssertionError(f"{name} did not stop on SIGTERM")
            if name != "logger" and rc not in (0, -9):
                raise AssertionError(f"{name} exited with {rc}:\n{self.log(name)}")

    def dump(self):
        for name in self.procs:
            sys.stderr.write(f"---- {name} log ----\n{self.log(name)[-4000:]}\n")


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


def task_msg(task_id, start, goal, seed=1):
    """A task_t for the SSL example object."""
    import math  # noqa: F401
    t = pushgrasp.task_t()
    t.utime = int(time.time() * 1e6)
    t.task_id = task_id
    t.seed = seed
    t.object.name = "SSL"
    t.object.class_name = "SSL"
    t.object.dims = [0.03, 0.03, 0.10]
    t.object.mass = 0.1
    t.object.friction = 0.5
    t.start.x, t.start.y, t.start.ori = start
    t.goal.x, t.goal.y, t.goal.ori = goal
    t.mode, t.rule, t.replanning, t.engine = "push", "ours", True, "bullet"
    return t


def run_task(sys_, task, seconds=240):
    """Publishes a task (again while unheard) and returns its final exec_status_t."""
    statuses = []

    def on(_c, data):
        try:
            s = pushgrasp.exec_status_t.decode(data)
        except ValueError:
            return
        if s.task_id == task.task_id:
            statuses.append(s)

    sub = sys_.lc.subscribe("PUSHGRASP_EXEC_STATUS", on)
    sys_.lc.publish("PUSHGRASP_TASK", task.encode())
    deadline = time.time() + seconds
    resend = time.time() + 3
    while time.time() < deadline and not any(s.state in ("reached", "failed") for s in statuses):
        sys_.handle(0.1)
        if not statuses and time.time() > resend:
            sys_.lc.publish("PUSHGRASP_TASK", task.encode())
            resend = time.time() + 3
    sys_.lc.unsubscribe(sub)
    ends = [s for s in statuses if s.state in ("reached", "failed")]
    check(ends, f"task {task.task_id} did not end within {seconds} s; states {[s.state for s in statuses]}")
    return ends[0], statuses


# --- cases -------------------------------------------------------------------------------------

def case_task(s):
    """task -> plan -> execution -> status, with the object state and outcomes on the bus."""
    s.plan()
    s.exec()
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec")
    states = []
    s.lc.subscribe("PUSHGRASP_OBJECT_STATE", lambda c, d: states.append(pushgrasp.object_state_t.decode(d)))
    end, statuses = run_task(s, task_msg(11, (0.20, 0.10, 38), (0.10, 0.20, 60)))
    seen = [x.state for x in statuses]
    check("planning" in seen and "executing" in seen, f"status stream {seen}")
    check(end.state == "reached", f"case 1 not reached: {end.message}")
    check(end.actions_done >= 1 and end.distance <= 0.03, f"end {end.actions_done} actions, {end.distance} m")
    check(os.path.getsize(os.path.join(s.dir, "experience.lcmlog")) > 0, "experience file is empty")


def case_learning(s):
    """outcomes reach pushgrasp-learn serve; its model reaches the planner; a later plan uses it."""
    s.plan()
    s.learn()
    s.exec()
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec", "pushgrasp-learn")

    before = plan_trials(s, 900001)
    end, _ = run_task(s, task_msg(12, (0.20, 0.10, 38), (0.10, 0.20, 60)))
    check(end.actions_done >= 1, "no action executed")
    time.sleep(1.0)
    after = plan_trials(s, 900002)
    check(after >= before + end.actions_done - 0.5,
          f"planner model trials {before} -> {after} after {end.actions_done} executed actions")
    check(os.path.exists(os.path.join(s.dir, "models", "SSL.pgmodel")), "learner did not save its model")


def case_experience(s):
    """The live system learns with the learner's setting (learner.experience.push_weight): after tasks in
    a world unlike the prior (the Bullet fixture model, executed in ODE), every row an executed push
    used holds its observed outcomes with more probability, by that weight, and the planner plans
    with the moved rows."""
    weight = 10
    learner_yaml = os.path.join(os.path.dirname(s.config), "learner.yaml")
    with open(learner_yaml) as f:
        text = f.read()
    text2, n = re.subn(r"^(    (?:push|grasp)_weight:) [0-9.e+-]+ ", rf"\g<1> {weight} ", text, flags=re.M)
    check(n == 2 and text2.count(f"_weight: {weight} ") == 2, "learner.yaml: no experience weights to set")
    with open(learner_yaml, "w") as f:
        f.write(text2)
    def model_file(path):
        events = [ev for ev in lcm.EventLog(path, "r") if ev.channel == "PUSHGRASP_MODEL"]
        check(len(events) == 1, f"{path}: {len(events)} models")
        return pushgrasp.transition_model_t.decode(events[0].data)

    prior = model_file(MODEL)
    s.plan()
    s.learn()
    s.exec()
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec", "pushgrasp-learn")
    planned_before = plan_trials(s, 900011)
    for k, (start, goal) in enumerate([((0.20, 0.10, 38), (0.10, 0.20, 60)), ((0.15, 0.20, 0), (0.15, 0.09, 0))]):
        t = task_msg(30 + k, start, goal)
        t.mode, t.rule, t.engine = "push", "ours", "ode"
        run_task(s, t)
    # every outcome the executor reported, from its experience file (what the learner was sent)
    time.sleep(3)
    outcomes = [pushgrasp.action_outcome_t.decode(ev.data)
                for ev in lcm.EventLog(os.path.join(s.dir, "experience.lcmlog"), "r")
                if ev.channel == "PUSHGRASP_ACTION_OUTCOME"]
    pushes = [o for o in outcomes if o.kind == 0]
    check(pushes, f"no push was executed ({len(outcomes)} outcomes)")
    learned = s.log("learn").count("learned from task")
    check(learned == len(outcomes), f"the learner learned {learned} of the {len(outcomes)} outcomes sent")
    after = model_file(os.path.join(s.dir, "models", "SSL.pgmodel"))

    def table(m):
        counts, totals = {}, {}
        for r, o, c in zip(m.push_row, m.push_outcome, m.push_count):
            counts[(r, o)] = c
            totals[r] = totals.get(r, 0.0) + c
        return counts, totals

    def canonical_row(m, ori, part):
        # canonicalOf: the face down and up of orientation `ori` (72 = 6 faces x 12 yaws)
        return (ori // 12) * m.num_parts + part

    c0, t0 = table(prior)
    c1, t1 = table(after)
    alpha = prior.push_prior
    used = {}
    for o in pushes:
        row = canonical_row(prior, o.ori, o.part)
        used.setdefault(row, []).append(o.cell * 72 + o.outcome_ori)
    for row, seen in used.items():
        check(abs(t1.get(row, 0) - t0.get(row, 0) - weight * len(seen)) < 1e-6,
              f"row {row}: {len(seen)} pushes moved its trials {t0.get(row, 0)} -> {t1.get(row, 0)}, not by {weight} each")
        # moved towards what was observed: closer in total variation to the row's observed outcomes
        def tv(counts, total):
            seen_p = {o: seen.count(o) / len(seen) for o in set(seen)}
            model_p = {o: (counts.get((row, o), 0) + alpha) / (total + 648 * alpha) for o in range(648)}
            return 0.5 * sum(abs(model_p[o] - seen_p.get(o, 0.0)) for o in range(648))
        d0, d1 = tv(c0, t0.get(row, 0)), tv(c1, t1.get(row, 0))
        check(d1 < d0, f"row {row}: {len(seen)} observed outcomes, the row moved away from them ({d0} -> {d1})")
    planned_after = plan_trials(s, 900012)
    check(abs(planned_after - planned_before - weight * len(pushes)) < 1e-6,
          f"the planner's model: {planned_before} -> {planned_after} trials after {len(pushes)} pushes of weight {weight}")


def case_unsaved(s):
    """A learned model that cannot be saved is not published: the planner keeps the model it had
    and the learner says why (its model file is a folder here)."""
    os.makedirs(os.path.join(s.dir, "models", "SSL.pgmodel"))
    s.plan()
    s.learn()
    s.exec()
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec", "pushgrasp-learn")
    before = plan_trials(s, 900021)
    models = []
    s.lc.subscribe("PUSHGRASP_MODEL", lambda c, d: models.append(d))
    t = task_msg(40, (0.15, 0.20, 0), (0.15, 0.09, 0))
    t.mode, t.rule = "push", "ours"
    end, _ = run_task(s, t)
    check(end.actions_done >= 1, "no action executed")
    deadline = time.time() + 3
    while time.time() < deadline:
        s.handle(0.1)
    check(not models, f"{len(models)} models published that could not be saved")
    check(plan_trials(s, 900022) == before, "the planner's model changed")
    check("cannot save the learned model, not published" in s.log("learn"), "the learner did not say why")


def plan_trials(s, rid):
    """model_trials of the planner's answer to a small push request."""
    req = pushgrasp.plan_request_t()
    req.request_id = rid
    req.seed = 5
    req.object = task_msg(0, (0, 0, 0), (0, 0, 0)).object
    req.start.x, req.start.y, req.start.ori = 0.15, 0.15, 0
    req.goal.x, req.goal.y, req.goal.ori = 0.09, 0.15, 0
    req.mode, req.rule = "push", "paper"
    for _ in range(3):
        plans = s.collect("PUSHGRASP_PLAN", pushgrasp.plan_t, 5, until=lambda g: any(p.request_id == rid for p in g),
                          send=lambda: s.lc.publish("PUSHGRASP_PLAN_REQUEST", req.encode()))
        plans = [p for p in plans if p.request_id == rid]
        if plans:
            return plans[0].model_trials
    raise AssertionError(f"no plan for request {rid}")


def case_replay(s):
    """lcm-logplayer on a captured log drives a fresh planner to the same plans."""
    log = os.path.join(s.dir, "run.lcmlog")
    s.logger(log)
    s.plan()
    s.exec()
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec")
    run_task(s, task_msg(13, (0.20, 0.10, 38), (0.10, 0.20, 60)))
    time.sleep(0.5)
    s.stop()
    s.procs = {}
    original = {}
    for ev in lcm.EventLog(log, "r"):
        if ev.channel == "PUSHGRASP_PLAN":
            p = pushgrasp.plan_t.decode(ev.data)
            original.setdefault(p.request_id, p)
    check(original, "the log holds no plans")

    s2 = System("replay2")
    s2.config = s.config
    try:
        s2.plan()
        s2.wait_beats("pushgrasp-plan")
        player = subprocess.Popen(["lcm-logplayer", f"--lcm-url={s2.url}", "-e",
                                   "PUSHGRASP_(PLAN_REQUEST|MODEL|REACH_MAP)", log])
        replayed = s2.collect("PUSHGRASP_PLAN", pushgrasp.plan_t, 60,
                              until=lambda g: set(original) <= {p.request_id for p in g})
        player.wait(timeout=60)
        got = {p.request_id: p for p in replayed}
        for rid, p in original.items():
            check(rid in got, f"request {rid} was not answered on replay")
            q = got[rid]
            a = [(x.part, x.gripper_roll, x.expected.x, x.expected.y, x.expected.ori) for x in p.actions]
            b = [(x.part, x.gripper_roll, x.expected.x, x.expected.y, x.expected.ori) for x in q.actions]
            check(p.status == q.status and a == b and p.num_nodes == q.num_nodes and p.targets == q.targets,
                  f"request {rid}: replayed plan differs ({p.status}/{len(a)} vs {q.status}/{len(b)})")
        s2.stop()
    except BaseException:
        s2.dump()
        raise


def case_kill(s):
    """kill -9 of the planner mid-task and a restart: the task finishes."""
    s.config = s.make_config(plan_timeout_s=2, plan_retries=10)
    plan = s.plan()
    s.exec()
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec")
    plan.kill()  # SIGKILL before the task: the executor's request goes unanswered
    plan.wait()
    statuses = []

    def on(_c, d):
        x = pushgrasp.exec_status_t.decode(d)
        if x.task_id == 14:
            statuses.append(x)

    s.lc.subscribe("PUSHGRASP_EXEC_STATUS", on)
    t = task_msg(14, (0.20, 0.10, 38), (0.10, 0.20, 60))
    s.lc.publish("PUSHGRASP_TASK", t.encode())
    deadline = time.time() + 8
    while time.time() < deadline:
        s.handle(0.1)
    check(any("silent" in x.message or "retrying" in x.message or "no planner" in x.message for x in statuses),
          f"the executor did not say the planner is silent: {[x.message for x in statuses]}")
    s.plan()  # restart
    end, _ = run_task(s, t)  # the task id is already known: this only waits for the end
    check(end.state == "reached", f"task did not finish after the planner restart: {end.message}")


def case_silent(s):
    """no planner at all: the executor says so and fails the task instead of hanging."""
    s.config = s.make_config(plan_timeout_s=1.5, plan_retries=2)
    s.exec()
    s.wait_beats("pushgrasp-exec")
    end, statuses = run_task(s, task_msg(15, (0.20, 0.10, 38), (0.10, 0.20, 60)), seconds=30)
    check(end.state == "failed", f"expected failed, got {end.state}")
    check("no plan" in end.message, f"end message: {end.message}")
    check(any("planner" in x.message for x in statuses if x.state == "planning"), "no word about the planner")


def case_garbage(s):
    """garbage on every channel leaves every service running and serving."""
    s.plan()
    s.learn()
    s.exec()
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec", "pushgrasp-learn")
    channels = ["PUSHGRASP_TASK", "PUSHGRASP_PLAN_REQUEST", "PUSHGRASP_PLAN", "PUSHGRASP_MODEL",
                "PUSHGRASP_REACH_MAP", "PUSHGRASP_ACTION_OUTCOME", "PUSHGRASP_EXEC_STATUS",
                "PUSHGRASP_OBJECT_STATE", "PUSHGRASP_JOINT_TRAJECTORY", "PUSHGRASP_HEARTBEAT"]
    rng = random.Random(7)
    samples = [b"", b"\x00", b"garbage", bytes(rng.randrange(256) for _ in range(3000))]
    # right fingerprints with nonsense inside
    bad_task = task_msg(16, (float("nan"), 0.1, 0), (0.1, 0.1, 500))
    samples_typed = {"PUSHGRASP_TASK": [bad_task.encode(), task_msg(17, (5.0, 5.0, 0), (0.1, 0.1, 0)).encode()]}
    req = pushgrasp.plan_request_t()
    req.request_id = 424242
    req.object.class_name = "XYZ"
    samples_typed["PUSHGRASP_PLAN_REQUEST"] = [req.encode()]
    outcome = pushgrasp.action_outcome_t()
    outcome.class_name = "SSL"
    outcome.dims = [0.03, 0.03, 0.10]
    outcome.part = 99
    samples_typed["PUSHGRASP_ACTION_OUTCOME"] = [outcome.encode()]
    for ch in channels:
        for data in samples + samples_typed.get(ch, []):
            s.lc.publish(ch, data)
        # a valid fingerprint followed by a truncated body
        if ch in samples_typed:
            s.lc.publish(ch, samples_typed[ch][0][:12])
    answered = []
    for _ in range(5):  # UDP may drop the request in the flood: send it again until answered
        plans = s.collect("PUSHGRASP_PLAN", pushgrasp.plan_t, 3, until=lambda g: any(p.request_id == 424242 for p in g))
        answered = [p for p in plans if p.request_id == 424242]
        if answered:
            break
        s.lc.publish("PUSHGRASP_PLAN_REQUEST", req.encode())
    check(answered and answered[0].status in (pushgrasp.plan_t.FAILED, pushgrasp.plan_t.INVALID_START, pushgrasp.plan_t.INVALID_GOAL) and answered[0].reason,
          "a garbage request got no failed plan with a reason")
    for name, p in s.procs.items():
        check(p.poll() is None, f"{name} died on garbage:\n{s.log(name)}")
    beats = s.wait_beats("pushgrasp-plan", "pushgrasp-exec", "pushgrasp-learn")
    check(sum(b.rejected for b in beats) > 0, "no service counted a rejected message")
    end, _ = run_task(s, task_msg(18, (0.20, 0.10, 38), (0.10, 0.20, 60)))
    check(end.state == "reached", f"after the garbage, case 1 was not reached: {end.message}")


def case_client(s):
    """the Python client sends a task and prints the status stream to the end."""
    s.plan()
    s.exec()
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec")
    r = s.client("wait", "pushgrasp-plan", "pushgrasp-exec", "--timeout", "20")
    check(r.returncode == 0, f"client wait: {r.stderr}")
    r = s.client("task", "--start", CASE1[0], "--goal", CASE1[1], "--task-id", "19", "--rule", "ours",
                 "--mode", "mixed")
    check(r.returncode == 0, f"client task failed ({r.returncode}): {r.stdout}\n{r.stderr}")
    check("[reached" in r.stdout and "[executing" in r.stdout, f"client output:\n{r.stdout}")
    r = s.client("task", "--start", "0.1,nan,0", "--goal", CASE1[1])
    check(r.returncode == 2 and r.stderr.startswith("error:"), f"bad pose: {r.returncode} {r.stderr}")


def case_policy(s):
    """exec serve --planner policy: no planner process, the policy's action at every observed state."""
    cfg = s.config
    text = open(cfg).read()
    for key, value in (("data_dir", DATA), ("model_dir", ".")):
        lines = [f"{key}: {value}" if line.startswith(key + ":") else line for line in text.splitlines()]
        check(lines != text.splitlines(), f"{key} is not in config/pushgrasp.yaml")
        text = "\n".join(lines) + "\n"
    text += "map_file: reach.pgmap\n"  # absent by default (<robot name>.pgmap): the fixture's map
    open(cfg, "w").write(text)
    s.exec("--planner", "policy")
    s.wait_beats("pushgrasp-exec")
    task = task_msg(21, (0.20, 0.10, 38), (0.10, 0.20, 60))
    task.mode = "mixed"
    end, statuses = run_task(s, task)
    seen = [x.state for x in statuses]
    check(end.state == "reached", f"case 1 with the policy not reached: {end.message}; {seen}")
    asked = sum(1 for x in statuses if x.state == "planning" and "policy" in x.message)
    check(asked == end.actions_done and "replanning" not in seen and end.replans == 0,
          f"{asked} requests for {end.actions_done} actions, states {seen}")
    check(0 < end.planned_probability <= 1, f"planned probability {end.planned_probability}")
    check("planner policy" in s.log("exec"), "the executor does not say it follows the policy")


def objects_yaml():
    import yaml
    with open(os.path.join(ROOT, "config", "objects.yaml")) as f:
        return {o["class"]: o for o in yaml.safe_load(f)["objects"]}


def case_objects(s):
    """the client's --object: the example object of objects.yaml (class or name), the defaults
    mixed + ours; a bad objects.yaml or object is refused in one line, exit 2."""
    want = objects_yaml()
    for which, cls in (("MMM", "MMM"), ("glue_stick", "SSL"), (None, "SSL")):
        tasks = []
        sub = s.lc.subscribe("PUSHGRASP_TASK", lambda _c, d: tasks.append(pushgrasp.task_t.decode(d)))
        args = ["task", "--start", CASE1[0], "--goal", CASE1[1], "--timeout", "1", "--task-id", "5"]
        p = subprocess.Popen([sys.executable, CLIENT, "--lcm-url", s.url, *args, *(["--object", which] if which else [])],
                             env=s.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 10
        while not tasks and time.time() < deadline:
            s.handle(0.1)
        p.communicate(timeout=20)
        s.lc.unsubscribe(sub)
        check(tasks, f"--object {which}: no task published")
        t, o = tasks[0], want[cls]
        check(t.object.class_name == cls and t.object.name == o["name"], f"--object {which}: {t.object.name}")
        check(abs(t.object.mass - o["mass_kg"]) < 1e-12 and abs(t.object.friction - o["friction"]) < 1e-12,
              f"--object {which}: mass {t.object.mass} friction {t.object.friction}, objects.yaml {o}")
        check(list(t.object.dims) == sorted(o["dims_m"]), f"--object {which}: dims {list(t.object.dims)}")
        check(t.mode == "mixed" and t.rule == "ours", f"defaults: mode {t.mode}, rule {t.rule}")
    r = s.client("task", "--start", CASE1[0], "--goal", CASE1[1], "--object", "teapot")
    check(r.returncode == 2 and r.stderr.startswith("error: --object 'teapot'") and len(r.stderr.splitlines()) == 1,
          f"unknown object: {r.returncode} {r.stderr}")
    cdir = os.path.join(s.dir, "config")
    with open(os.path.join(cdir, "objects.yaml")) as f:
        text = f.read()
    with open(os.path.join(cdir, "objects.yaml"), "w") as f:
        f.write(text.replace("mass_kg: 0.040", "mass_kg: -1"))
    r = s.client("--config", s.config, "task", "--start", CASE1[0], "--goal", CASE1[1])
    check(r.returncode == 2 and "objects[2].mass_kg" in r.stderr and len(r.stderr.splitlines()) == 1,
          f"bad mass: {r.returncode} {r.stderr}")
    with open(os.path.join(cdir, "objects.yaml"), "w") as f:
        f.write("objects: [\n")
    r = s.client("task", "--config", s.config, "--start", CASE1[0], "--goal", CASE1[1])
    check(r.returncode == 2 and "not YAML" in r.stderr, f"malformed YAML: {r.returncode} {r.stderr}")
    r = s.client("frobnicate")
    check(r.returncode == 2 and "frobnicate" in r.stderr, f"unknown command: {r.returncode} {r.stderr}")
    r = s.client("watch", "--timeout", "-3")
    check(r.returncode == 2 and r.stderr.startswith("error:"), f"negative timeout: {r.returncode} {r.stderr}")


def case_watch(s):
    """pushgrasp-report watch renders a live run's pages as its plans arrive (the same PNGs as
    pushgrasp-report run of the run's log), through a garbage plan message; the client's watch
    prints the task's status to its end."""
    log = os.path.join(s.dir, "run.lcmlog")
    s.logger(log)
    s.plan()
    s.exec()
    live = os.path.join(s.dir, "live")
    s.start("report", f"{BIN}/pushgrasp-report", "--config", s.config, "watch", "--out", live, "--tasks", "1",
            "--timeout", "300")
    s.wait_beats("pushgrasp-plan", "pushgrasp-exec", "pushgrasp-report")
    s.lc.publish("PUSHGRASP_PLAN", b"\x00garbage, not a plan_t")
    watcher = subprocess.Popen([sys.executable, CLIENT, "--lcm-url", s.url, "watch", "--task-id", "23",
                                "--timeout", "300"], env=s.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    time.sleep(0.5)
    r = s.client("task", "--start", CASE1[0], "--goal", CASE1[1], "--task-id", "23")
    check(r.returncode == 0, f"task: {r.returncode} {r.stdout} {r.stderr}")
    out, err = watcher.communicate(timeout=60)
    check(watcher.returncode == 0 and "[reached" in out and "[executing" in out,
          f"client watch: {watcher.returncode}\n{out}\n{err}")
    rc = s.procs["report"].wait(timeout=60)
    check(rc == 0, f"pushgrasp-report watch exited {rc}:\n{s.log('report')}")
    index = open(os.path.join(live, "index.html")).read()
    check("Task 23" in index and "reached" in index and "1 undecodable" in index, f"live index:\n{index}")
    check("does not decode" in s.log("report"), "the garbage plan was not logged")
    time.sleep(0.5)
    s.procs["logger"].send_signal(signal.SIGINT)
    s.procs["logger"].wait(timeout=10)
    after = os.path.join(s.dir, "after")
    r = subprocess.run([f"{BIN}/pushgrasp-report", "--config", s.config, "run", log, "--out", after],
                       capture_output=True, text=True)
    check(r.returncode == 0, f"report run: {r.stderr}")
    pngs = sorted(f for f in os.listdir(after) if f.endswith(".png"))
    check(pngs and pngs == sorted(f for f in os.listdir(live) if f.endswith(".png")),
          f"pages: live {sorted(os.listdir(live))}, from the log {pngs}")
    for f in pngs:
        with open(os.path.join(live, f), "rb") as a, open(os.path.join(after, f), "rb") as b:
            check(a.read() == b.read(), f"{f}: the live page differs from the log's")


def case_watch_burst(s):
    """pushgrasp-report watch sees a task's end that comes in a burst of statuses while it draws a
    page: a plan for task 41, then 200 statuses and the end at once (liblcm's default queue of 30
    messages per channel lost the end while the page was drawn; the watch then never ended)."""
    plan_file = os.path.join(s.dir, "case1.pgplan")
    r = subprocess.run([f"{BIN}/pushgrasp-plan", "--config", s.config, "solve", "--map", MAP, "--model", MODEL,
                        "--start", CASE1[0], "--goal", CASE1[1], "--out", plan_file], env=s.env,
                       capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, f"plan solve: {r.returncode} {r.stderr}")
    log = lcm.EventLog(plan_file, "r")
    plan = pushgrasp.plan_t.decode(next(iter(log)).data)
    log.close()
    plan.task_id = 41
    live = os.path.join(s.dir, "live")
    s.start("report", f"{BIN}/pushgrasp-report", "--config", s.config, "watch", "--out", live, "--tasks", "1",
            "--timeout", "60")
    s.wait_beats("pushgrasp-report")
    status = pushgrasp.exec_status_t()
    status.task_id = 41
    status.actions_planned = plan.num_actions
    s.lc.publish("PUSHGRASP_PLAN", plan.encode())
    for i in range(200):
        status.utime = int(time.time() * 1e6)
        status.state, status.message, status.actions_done = "executing", f"step {i}", i % max(1, plan.num_actions)
        s.lc.publish("PUSHGRASP_EXEC_STATUS", status.encode())
    status.state, status.message = "reached", "reached the goal"
    s.lc.publish("PUSHGRASP_EXEC_STATUS", status.encode())
    try:
        rc = s.procs["report"].wait(timeout=90)
    except subprocess.TimeoutExpired:
        raise AssertionError(f"the watch did not end:\n{s.log('report')}")
    check(rc == 0, f"pushgrasp-report watch exited {rc}:\n{s.log('report')}")
    check("1 of 1" not in s.log("report") and "ended before the watch stopped" not in s.log("report"),
          f"the watch ran out its time instead of seeing the end:\n{s.log('report')}")
    index = open(os.path.join(live, "index.html")).read()
    check("Task 41" in index and "reached" in index, f"live index:\n{index}")


def case_mismatch(s):
    """a map built for another robot is refused: at start (exit 2, one line) and over LCM (the
    old map kept, the reason logged, requests still answered)."""
    log = lcm.EventLog(MAP, "r")
    event = next(iter(log))
    log.close()
    other = pushgrasp.reach_map_t.decode(event.data)
    other.robot, other.robot_fingerprint = "iCubLisboa01", "0123456789abcdef"
    other_file = os.path.join(s.dir, "other.pgmap")
    out = lcm.EventLog(other_file, "w", overwrite=True)
    out.write_event(event.timestamp, event.channel, other.encode())
    out.close()
    why = "was built for robot 'iCubLisboa01' (fingerprint 0123456789abcdef)"
    r = subprocess.run([f"{BIN}/pushgrasp-plan", "serve", "--config", s.config, "--map", other_file, "--model", MODEL],
                       env=s.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
    check(r.returncode == 2 and r.stderr.startswith("error: ") and r.stderr.count("\n") == 1 and why in r.stderr
          and "--allow-map-mismatch" in r.stderr, f"serve with another robot's map: {r.returncode} {r.stderr!r}")
    s.plan()
    s.wait_beats("pushgrasp-plan")
    s.lc.publish("PUSHGRASP_REACH_MAP", other.encode())
    deadline = time.time() + 20
    while time.time() < deadline and why not in s.log("plan"):
        s.handle(0.1)
    check(why in s.log("plan"), f"the refused map was not logged:\n{s.log('plan')}")
    check("reach map swapped in" not in s.log("plan"), "a map of another robot was swapped in")
    req = pushgrasp.plan_request_t()
    req.request_id = 515151
    req.object.class_name = "XYZ"
    answered = []
    for _ in range(5):
        plans = s.collect("PUSHGRASP_PLAN", pushgrasp.plan_t, 3, until=lambda g: any(p.request_id == 515151 for p in g),
                          send=lambda: s.lc.publish("PUSHGRASP_PLAN_REQUEST", req.encode()))
        answered = [p for p in plans if p.request_id == 515151]
        if answered:
            break
    check(answered and answered[0].reason, "after the refused map, a request got no answer")
    check(s.procs["plan"].poll() is None, f"plan died:\n{s.log('plan')}")


CASES = {n[5:]: f for n, f in globals().items() if n.startswith("case_")}

if __name__ == "__main__":
    name = sys.argv[1]
    s = System(name)
    try:
        CASES[name](s)
        s.stop()
    except BaseException:
        s.dump()
        for p in s.procs.values():
            if p.poll() is None:
                p.kill()
        raise
    print(f"system {name}: ok")

#!/usr/bin/env python3
"""pushgrasp-sim as a real process over real LCM (udpm, ttl=0, a private port per run), driven from
Python with the generated types and PyPI's lcm.

  sim_test.py CASE [ENGINE]   CASE: track, refuse, reset, garbage; ENGINE: bullet (default) or ode

track:   a joint trajectory is accepted, tracked (TRACKING) and reported DONE at its last waypoint,
         in simulated time (utime), with the tool error small.
refuse:  NaN, out-of-limit and too-fast trajectories come back REFUSED with the reason, and the
         joints do not move.
reset:   SIM_CONTROL puts the object at a task's start: OBJECT_STATE reports it there (camera noise
         of a few mm) with the task id, ARM_STATE the posture asked for; a reset off the table is
         refused and counted, the sim keeps serving.
garbage: undecodable or nonsensical messages on the sim's three channels are counted as rejected
         (heartbeat), the sim keeps serving and answers a good command afterwards.
Every case ends with SIGTERM and checks a clean exit (0). ARM_STATE names the sim's engine.
"""
import math
import os
import random
import select
import signal
import subprocess
import sys
import tempfile
import time

BIN = os.environ["PUSHGRASP_BIN_DIR"]
sys.path.insert(0, os.environ["PUSHGRASP_PYTHON_TYPES"])
import lcm  # noqa: E402
import pushgrasp  # noqa: E402

S = pushgrasp.arm_state_t
ENGINE = "bullet"


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


class Sim:
    def __init__(self, name, engine="bullet", rate="max"):
        self.port = 7800 + (os.getpid() * 13 + random.randrange(1000)) % 1000
        self.url = f"udpm://239.255.76.67:{self.port}?ttl=0"
        self.dir = tempfile.mkdtemp(prefix=f"pushgrasp-sim-{name}-")
        self.log_path = os.path.join(self.dir, "sim.log")
        self.lc = lcm.LCM(self.url)
        log = open(self.log_path, "w")
        self.proc = subprocess.Popen([f"{BIN}/pushgrasp-sim", "serve", "--engine", engine, "--lcm-url", self.url, "--seed", "3",
                                      "--rate", rate],
                                     stdout=log, stderr=subprocess.STDOUT)
        self.states = []
        self.frames = []
        self.beats = []
        self.lc.subscribe("PUSHGRASP_ARM_STATE", lambda c, d: self.states.append(pushgrasp.arm_state_t.decode(d)))
        self.lc.subscribe("PUSHGRASP_OBJECT_STATE", lambda c, d: self.frames.append(pushgrasp.object_state_t.decode(d)))
        self.lc.subscribe("PUSHGRASP_HEARTBEAT", lambda c, d: self.beats.append(pushgrasp.heartbeat_t.decode(d)))

    def log(self):
        with open(self.log_path) as f:
            return f.read()

    def spin(self, seconds, until=None):
        end = time.time() + seconds
        while time.time() < end:
            r, _, _ = select.select([self.lc.fileno()], [], [], 0.05)
            if r:
                self.lc.handle()
            if until and until():
                return True
            check(self.proc.poll() is None, f"pushgrasp-sim died:\n{self.log()}")
        return until() if until else True

    def first_state(self):
        check(self.spin(60, lambda: self.states), f"no ARM_STATE from pushgrasp-sim:\n{self.log()}")
        return self.states[-1]

    def state_of(self, cid, status, seconds=30):
        ok = self.spin(seconds, lambda: any(s.command_id == cid and s.status == status for s in self.states))
        return [s for s in self.states if s.command_id == cid and s.status == status] if ok else []

    def command(self, cid, names, times, points):
        m = pushgrasp.arm_command_t()
        m.utime = int(time.time() * 1e6)
        m.command_id = cid
        m.action_index = -1
        m.motion = "test"
        m.num_joints = len(names)
        m.joint_names = list(names)
        m.num_points = len(times)
        m.time = list(times)
        m.positions = [list(p) for p in points]
        self.lc.publish("PUSHGRASP_ARM_COMMAND", m.encode())
        return m

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        try:
            rc = self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            raise AssertionError("pushgrasp-sim did not stop on SIGTERM")
        check(rc == 0, f"pushgrasp-sim exited {rc}:\n{self.log()}")


def move(q0, delta, duration, steps=10):
    q1 = [q + (delta if j % 2 == 0 else -delta) for j, q in enumerate(q0)]
    times = [duration * k / steps for k in range(1, steps + 1)]
    points = [[a + (b - a) * k / steps for a, b in zip(q0, q1)] for k in range(1, steps + 1)]
    return times, points


def case_track(s):
    st = s.first_state()
    names, q0 = list(st.joint_names), list(st.position)
    check(len(names) == 10 and st.robot == "iCubLisboa01", f"unexpected arm {st.robot} {names}")
    check(st.engine == ENGINE, f"ARM_STATE.engine {st.engine!r}, the sim was started with {ENGINE}")
    # keep inside the limits: a small move about the current posture
    times, points = move(q0, 0.1, 1.0)
    s.command(1, names, times, points)
    tracking = s.state_of(1, S.TRACKING)
    check(tracking, f"command 1 never reported TRACKING:\n{s.log()}")
    done = s.state_of(1, S.DONE, seconds=60)
    check(done, f"command 1 never reported DONE:\n{s.log()}")
    d = done[0]
    check(d.time_from_start >= 1.0 - 1e-6, f"DONE before the last waypoint ({d.time_from_start} s)")
    err = max(abs(a - b) for a, b in zip(d.position, points[-1]))
    check(err <= 0.011, f"ended {err} rad from the last waypoint")
    check(d.max_tool_error < 0.005, f"tool error up to {d.max_tool_error} m")
    # 100 Hz of simulated time while tracking: states 10 ms of utime apart (and one at once after
    # each command, in between); UDP may lose one now and then, so count and take the median
    ut = sorted({x.utime for x in s.states if x.command_id == 1 and x.status == S.TRACKING})
    gaps = [b - a for a, b in zip(ut, ut[1:])]
    check(len(ut) >= 95 and sorted(gaps)[len(gaps) // 2] == 10000,
          f"ARM_STATE not at 100 Hz of simulated time: {len(ut)} states, gaps {gaps[:10]}")


def case_refuse(s):
    st = s.first_state()
    names, q0 = list(st.joint_names), list(st.position)
    times, points = move(q0, 0.1, 1.0)
    bad_nan = [list(p) for p in points]
    bad_nan[4][2] = float("nan")
    bad_limit = [list(p) for p in points]
    bad_limit[-1][0] = 10.0
    fast_times = [t * 0.01 for t in times]
    cases = [(11, times, bad_nan, S.NOT_FINITE, "not finite"),
             (12, times, bad_limit, S.JOINT_LIMITS, "outside"),
             (13, fast_times, points, S.VELOCITY_LIMITS, "rad/s")]
    for cid, t, p, refusal, words in cases:
        s.command(cid, names, t, p)
        got = s.state_of(cid, S.REFUSED)
        check(got, f"command {cid} was not refused:\n{s.log()}")
        check(got[0].refusal == refusal and words in got[0].reason,
              f"command {cid}: refusal {got[0].refusal} '{got[0].reason}'")
    s.spin(1.0)
    last = s.states[-1]
    moved = max(abs(a - b) for a, b in zip(last.position, q0))
    check(moved < 1e-3, f"the arm moved {moved} rad after refused commands")
    check(all(x.status != S.TRACKING for x in s.states if x.command_id in (11, 12, 13)), "a refused command was tracked")


def reset_msg(cid, task, x, y, ori, seed=5):
    m = pushgrasp.sim_control_t()
    m.utime = int(time.time() * 1e6)
    m.control_id = cid
    m.command = pushgrasp.sim_control_t.RESET
    m.task_id = task
    m.object.name = "glue_stick"
    m.object.class_name = "SSL"
    m.object.dims = [0.03, 0.03, 0.10]
    m.object.mass = 0.04
    m.object.friction = 0.5
    m.pose.x, m.pose.y, m.pose.ori = x, y, ori
    m.num_joints = 0
    m.joint_names = []
    m.positions = []
    m.seed = seed
    return m


def case_reset(s):
    s.first_state()
    s.lc.publish("PUSHGRASP_SIM_CONTROL", reset_msg(4, 77, 0.20, 0.10, 3).encode())
    ok = s.spin(30, lambda: any(f.task_id == 77 for f in s.frames) and any(x.reset_id == 4 for x in s.states))
    check(ok, f"no OBJECT_STATE / ARM_STATE after the reset:\n{s.log()}")
    f = [f for f in s.frames if f.task_id == 77][-1]
    check(math.hypot(f.position[0] - 0.20, f.position[1] - 0.10) < 0.015 and f.on_table,
          f"the object is at {f.position[:2]}, not at (0.20, 0.10)")
    check(f.pose.ori == 3, f"orientation {f.pose.ori}, asked 3")
    check(f.utime < 10_000_000, f"OBJECT_STATE utime {f.utime} is not simulated time since the reset")
    # off the table: refused and counted, the sim keeps serving
    s.beats.clear()
    s.lc.publish("PUSHGRASP_SIM_CONTROL", reset_msg(5, 78, 0.50, 0.10, 0).encode())
    ok = s.spin(10, lambda: any(b.process == "pushgrasp-sim" and b.rejected >= 1 for b in s.beats))
    check(ok, f"an off-table reset was not counted as rejected:\n{s.log()}")
    check("off the table" in s.log(), "no warning names the off-table pose")
    s.spin(0.5)
    check(all(x.reset_id != 5 for x in s.states[-5:]), "the off-table reset was applied")


def case_garbage(s):
    st = s.first_state()
    rng = random.Random(11)
    samples = [b"", b"\x00", b"garbage", bytes(rng.randrange(256) for _ in range(2000))]
    bad_cmd = pushgrasp.arm_command_t()
    bad_cmd.command_id = -4
    bad_grip = pushgrasp.gripper_command_t()
    bad_grip.command_id = 3
    bad_grip.mode = 9
    bad_reset = reset_msg(6, 1, 0.1, 0.1, 0)
    bad_reset.object.class_name = "XYZ"
    bad_reset.object.dims = [float("nan"), 0.03, 0.1]
    typed = {"PUSHGRASP_ARM_COMMAND": bad_cmd.encode(), "PUSHGRASP_GRIPPER_COMMAND": bad_grip.encode(),
             "PUSHGRASP_SIM_CONTROL": bad_reset.encode()}
    sent = 0
    for ch, good_type in typed.items():
        for data in samples + [good_type, good_type[:12]]:
            s.lc.publish(ch, data)
            sent += 1
    ok = s.spin(20, lambda: any(b.process == "pushgrasp-sim" and b.rejected >= sent for b in s.beats))
    rejected = max([b.rejected for b in s.beats if b.process == "pushgrasp-sim"] or [0])
    check(ok, f"{rejected} of {sent} garbage messages counted as rejected:\n{s.log()}")
    # still serving: a good command is done
    times, points = move(list(st.position), 0.05, 0.3)
    s.command(21, list(st.joint_names), times, points)
    check(s.state_of(21, S.DONE, seconds=60), f"no DONE after the garbage:\n{s.log()}")


def main():
    global ENGINE
    case = sys.argv[1]
    ENGINE = sys.argv[2] if len(sys.argv) > 2 else "bullet"
    fn = {"track": case_track, "refuse": case_refuse, "reset": case_reset, "garbage": case_garbage}[case]
    # the tracking case in real time: its 100 Hz of states arrive at 100 a second, which a loaded
    # reader keeps up with (at --rate max they come as fast as the CPU allows, and under load the
    # kernel dropped a tenth of them before this process read them)
    s = Sim(case, ENGINE, "1" if case == "track" else "max")
    try:
        fn(s)
    except BaseException:
        s.proc.kill()
        raise
    s.stop()
    print(f"sim {case}: ok")


if __name__ == "__main__":
    main()

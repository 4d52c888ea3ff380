#!/usr/bin/env python3
"""pushgrasp client: send a task to the executor over LCM and follow it to the end.

  pushgrasp_client.py task --start 0.20,0.10,180:0:60 --goal 0.10,0.20,0:-90:0
  pushgrasp_client.py wait pushgrasp-plan pushgrasp-exec      # until their heartbeats arrive
  pushgrasp_client.py status                                  # print the status stream

Poses are X,Y,ORI: metres in the table frame and an orientation index 0..71 or alpha:beta:gamma
in degrees (snapped to the paper's table II). The LCM URL comes from --lcm-url or
$PUSHGRASP_LCM_URL (ttl=0 only). Exit codes: 0 reached / ready, 1 failed / timed out, 2 bad input.
Needs the generated Python types (build/python) and PyPI's lcm; tools/bootstrap provides both.
"""
import argparse
import math
import os
import select
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.environ.get("PUSHGRASP_PYTHON_TYPES", os.path.join(ROOT, "build", "python")))

try:
    import lcm
    import pushgrasp
except ImportError as e:  # pragma: no cover - a set-up problem, reported plainly
    sys.stderr.write(f"error: {e} (run tools/bootstrap, then use .venv/bin/python)\n")
    sys.exit(2)

DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"
SSL = ("SSL", (0.03, 0.03, 0.10), 0.1, 0.5)


def fail(msg):
    sys.stderr.write(f"error: {msg}\n")
    sys.exit(2)


def rotation(a, b, g):
    """R = Rz(g) Ry(b) Rx(a), radians."""
    ca, sa, cb, sb, cg, sg = math.cos(a), math.sin(a), math.cos(b), math.sin(b), math.cos(g), math.sin(g)
    return [
        [cg * cb, cg * sb * sa - sg * ca, cg * sb * ca + sg * sa],
        [sg * cb, sg * sb * sa + cg * ca, sg * sb * ca - cg * sa],
        [-sb, cb * sa, cb * ca],
    ]


TABLE2 = [(0, 0), (90, 0), (0, 270), (180, 0), (270, 0), (0, 90)]


def orientation_index(text):
    if ":" not in text:
        try:
            i = int(text)
        except ValueError:
            fail(f"orientation '{text}': an index 0..71 or alpha:beta:gamma in degrees")
        if not 0 <= i < 72:
            fail(f"orientation {i} is outside 0..71")
        return i
    try:
        a, b, g = (math.radians(float(v)) for v in text.split(":"))
    except ValueError:
        fail(f"orientation '{text}': alpha:beta:gamma in degrees")
    if not all(math.isfinite(v) for v in (a, b, g)):
        fail(f"orientation '{text}' is not finite")
    target = rotation(a, b, g)
    best, best_err = 0, 1e9
    for i in range(72):
        ra, rb = TABLE2[i // 12]
        r = rotation(math.radians(ra), math.radians(rb), math.radians(30 * (i % 12)))
        tr = sum(target[k][j] * r[k][j] for k in range(3) for j in range(3))
        err = math.acos(max(-1.0, min(1.0, (tr - 1) / 2)))
        if err < best_err - 1e-9:
            best, best_err = i, err
    return best


def pose(text):
    parts = text.split(",")
    if len(parts) != 3:
        fail(f"pose '{text}': X,Y,ORI")
    try:
        x, y = float(parts[0]), float(parts[1])
    except ValueError:
        fail(f"pose '{text}': X and Y are metres")
    if not (math.isfinite(x) and math.isfinite(y)):
        fail(f"pose '{text}' is not finite")
    p = pushgrasp.object_pose_t()
    p.x, p.y, p.ori = x, y, orientation_index(parts[2])
    return p


def check_lcm_url(url):
    """The project's one LCM URL rule (libs/messaging checkLcmUrl; both are tested against
    tests/data/lcm_urls.txt). Returns the URL to use; raises ValueError naming the reason."""
    def refuse(why):
        raise ValueError(f"LCM URL '{url}': {why}")
    if url.startswith("memq://") or url.startswith("file://"):
        return url
    if not url.startswith("udpm://"):
        refuse("use udpm://ADDR:PORT?ttl=0, memq:// or file://")
    rest = url[len("udpm://"):]
    where, sep, query = rest.partition("?")
    if any(c not in "0123456789.:" for c in where):
        refuse(f"expected udpm://ADDR:PORT with a numeric address, got '{where}'")
    if not sep:
        return url + "?ttl=0"
    keys = set()
    has_ttl = False
    for opt in query.split("&"):
        key, eq, value = opt.partition("=")
        if not eq or not key or "=" in value:
            refuse(f"option '{opt}' is not KEY=VALUE")
        if key in keys:
            refuse(f"option '{key}' given twice")
        keys.add(key)
        digits = value != "" and all(c in "0123456789" for c in value)
        if key == "ttl":
            if value != "0":
                refuse(f"ttl={value} would leave this host; pushgrasp only uses ttl=0")
            has_ttl = True
        elif key == "recv_buf_size":
            if not digits or len(value) > 10:
                refuse(f"recv_buf_size={value} is not a byte count")
        else:
            refuse(f"unknown option '{key}' (ttl, recv_buf_size)")
    return url if has_ttl else url + "&ttl=0"


def connect(url):
    try:
        url = check_lcm_url(url)
    except ValueError as e:
        fail(str(e))
    return lcm.LCM(url)


def handle(lc, seconds):
    rd, _, _ = select.select([lc.fileno()], [], [], seconds)
    if rd:
        lc.handle()


def cmd_wait(args):
    lc = connect(args.lcm_url)
    seen = set()

    def on_beat(_channel, data):
        try:
            seen.add(pushgrasp.heartbeat_t.decode(data).process)
        except ValueError:
            pass

    lc.subscribe("PUSHGRASP_HEARTBEAT", on_beat)
    deadline = time.time() + args.timeout
    while time.time() < deadline:
        if all(s in seen for s in args.services):
            print("ready: " + ", ".join(args.services))
            return 0
        handle(lc, 0.2)
    sys.stderr.write("error: no heartbeat from " + ", ".join(s for s in args.services if s not in seen) + "\n")
    return 1


def cmd_task(args):
    lc = connect(args.lcm_url)
    task = pushgrasp.task_t()
    task.utime = int(time.time() * 1e6)
    task.task_id = args.task_id
    task.seed = args.seed
    name, dims, mass, friction = SSL
    task.object.name = f"{name} example"
    task.object.class_name = name
    task.object.dims = list(dims)
    task.object.mass = mass
    task.object.friction = friction
    task.start = pose(args.start)
    task.goal = pose(args.goal)
    task.mode = args.mode
    task.rule = args.rule
    task.replanning = not args.no_replan
    task.engine = args.engine
    end = {}

    def on_status(_channel, data):
        try:
            s = pushgrasp.exec_status_t.decode(data)
        except ValueError:
            return
        if s.task_id != args.task_id:
            return
        end["heard"] = True
        print(f"[{s.state:<10}] {s.message}  ({s.actions_done} actions, {s.replans} replans, "
              f"{s.distance:.3f} m to go)", flush=True)
        if s.state in ("reached", "failed"):
            end["state"] = s.state

    lc.subscribe("PUSHGRASP_EXEC_STATUS", on_status)
    lc.publish("PUSHGRASP_TASK", task.encode())
    deadline = time.time() + args.timeout
    resend = time.time() + 3
    while time.time() < deadline and "state" not in end:
        handle(lc, 0.2)
        if "heard" not in end and time.time() > resend:
            # UDP can drop: send the task again until the executor answers (it ignores repeats)
            resend = time.time() + 3
            lc.publish("PUSHGRASP_TASK", task.encode())
    if "state" not in end:
        sys.stderr.write(f"error: task {args.task_id} did not finish within {args.timeout} s\n")
        return 1
    return 0 if end["state"] == "reached" else 1


def cmd_status(args):
    lc = connect(args.lcm_url)

    def on_status(_channel, data):
        try:
            s = pushgrasp.exec_status_t.decode(data)
        except ValueError:
            return
        print(f"task {s.task_id} [{s.state}] {s.message}", flush=True)

    lc.subscribe("PUSHGRASP_EXEC_STATUS", on_status)
    deadline = time.time() + args.timeout
    while time.time() < deadline:
        handle(lc, 0.2)
    return 0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("--lcm-url", default=os.environ.get("PUSHGRASP_LCM_URL", DEFAULT_URL))
    sub = p.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("task", help="send a task and follow its status to the end")
    t.add_argument("--start", required=True)
    t.add_argument("--goal", required=True)
    t.add_argument("--task-id", type=int, default=1)
    t.add_argument("--seed", type=int, default=1)
    t.add_argument("--mode", default="push", choices=["push", "grasp", "mixed"])
    t.add_argument("--rule", default="paper", choices=["paper", "ours"])
    t.add_argument("--engine", default="bullet", choices=["bullet", "ode"])
    t.add_argument("--no-replan", action="store_true")
    t.add_argument("--timeout", type=float, default=120)
    w = sub.add_parser("wait", help="wait for the services' heartbeats")
    w.add_argument("services", nargs="+")
    w.add_argument("--timeout", type=float, default=30)
    s = sub.add_parser("status", help="print the status stream")
    s.add_argument("--timeout", type=float, default=60)
    args = p.parse_args(argv)
    return {"task": cmd_task, "wait": cmd_wait, "status": cmd_status}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())

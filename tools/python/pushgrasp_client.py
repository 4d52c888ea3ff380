#!/usr/bin/env python3
"""pushgrasp client: send a task to the executor over LCM and follow it to the end.

examples:
  pushgrasp_client.py objects                                 # the objects of config/objects.yaml
  pushgrasp_client.py wait pushgrasp-plan pushgrasp-exec      # until their heartbeats arrive
  pushgrasp_client.py watch --task-id 1 --timeout 300         # (another terminal) task 1's status, to its end
  pushgrasp_client.py task --start 0.20,0.10,180:0:60 --goal 0.10,0.20,0:-90:0   # case 1, mixed, our rule
  pushgrasp_client.py task --task-id 2 --object glue_stick --start 0.25,0.12,90:0:210 --goal 0.10,0.20,90:0:0  # case 2

--mode push --rule paper sends the paper's own experiment (push-only, its action rule): on the
iCub map it seldom reaches a goal on the robot's left (README, Benchmarks: Execution).

Poses are X,Y,ORI: metres in the table frame and an orientation index 0..71 or alpha:beta:gamma
in degrees (snapped to the paper's table II). The object of a task is the example object of its
class (or name) in objects.yaml, read through --config exactly as the C++ apps read it. The LCM
URL comes from --lcm-url or $PUSHGRASP_LCM_URL (ttl=0 only). Exit codes: 0 reached / ready,
1 failed / timed out, 2 bad input. Needs the generated Python types (build/python), PyPI's lcm
and PyYAML; tools/bootstrap provides them.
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
    # run as printed (tools/python/pushgrasp_client.py ...) by a python3 without lcm: the
    # checkout's .venv (tools/bootstrap) has it, so the client runs again under it, once
    venv_python = os.path.join(ROOT, ".venv", "bin", "python")
    if os.path.exists(venv_python) and not os.environ.get("PUSHGRASP_CLIENT_REEXEC"):
        os.environ["PUSHGRASP_CLIENT_REEXEC"] = "1"
        os.execv(venv_python, [venv_python, os.path.abspath(__file__)] + sys.argv[1:])
    sys.stderr.write(f"error: {e} (run tools/bootstrap, then use .venv/bin/python)\n")
    sys.exit(2)

DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"
DEFAULT_CONFIG = os.path.join(ROOT, "config", "pushgrasp.yaml")
CLASSES = ("SSS", "SSM", "SSL", "SMM", "SML", "MMM", "SLL", "MML", "MLL", "LLL")
STATES = ("claimed", "taken", "accepted", "planning", "executing", "replanning", "reached", "failed")


def fail(msg):
    sys.stderr.write(f"error: {msg}\n")
    sys.exit(2)


def load_yaml(path, key):
    """The top-level mapping of a config file; `key` must be in it."""
    try:
        import yaml  # only the commands that read config need PyYAML (task, objects)
    except ImportError as e:
        fail(f"{e} (run tools/bootstrap, then use .venv/bin/python)")
    try:
        with open(path, encoding="utf-8") as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    except yaml.YAMLError as e:
        fail(f"{path}: not YAML ({str(e).splitlines()[0]})")
    if not isinstance(doc, dict) or key not in doc:
        fail(f"{path}: {key}: missing")
    return doc


def load_objects(config):
    """The example objects of objects.yaml as named by the top-level config (relative to its
    folder), checked as libs/core checks them: {class: (name, (x, y, z) sorted, mass, friction)}."""
    top = load_yaml(config, "objects")
    name = top["objects"]
    if not isinstance(name, str):
        fail(f"{config}: objects: expected a file name")
    path = os.path.join(os.path.dirname(os.path.abspath(config)), name)
    doc = load_yaml(path, "objects")
    if not isinstance(doc["objects"], list) or not doc["objects"]:
        fail(f"{path}: objects: expected a list of objects")
    out = {}
    for i, o in enumerate(doc["objects"]):
        where = f"{path}: objects[{i}]"
        if not isinstance(o, dict):
            fail(f"{where}: expected a mapping")
        for k in ("name", "class", "dims_m", "mass_kg", "friction"):
            if k not in o:
                fail(f"{where}.{k}: missing")
        cls = o["class"]
        if cls not in CLASSES:
            fail(f"{where}.class: unknown object class '{cls}' (expected one of {' '.join(CLASSES)})")
        dims = o["dims_m"]
        if (not isinstance(dims, list) or len(dims) != 3
                or not all(isinstance(d, (int, float)) and not isinstance(d, bool) and 0 < d <= 1 for d in dims)):
            fail(f"{where}.dims_m: expected three sides in (0, 1] metres")
        mass, friction = o["mass_kg"], o["friction"]
        if isinstance(mass, bool) or not isinstance(mass, (int, float)) or not 0 < mass <= 100:
            fail(f"{where}.mass_kg: expected a mass in (0, 100] kg")
        if isinstance(friction, bool) or not isinstance(friction, (int, float)) or not 0 <= friction <= 10:
            fail(f"{where}.friction: expected a number in [0, 10]")
        if cls in out:
            fail(f"{where}.class: a second object of class {cls}")
        out[cls] = (str(o["name"]), tuple(sorted(float(d) for d in dims)), float(mass), float(friction))
    return out


def find_object(objects, which, config):
    """An object by class (SSL) or by name (glue_stick)."""
    for cls, spec in objects.items():
        if which in (cls, spec[0]):
            return cls, spec
    known = ", ".join(f"{spec[0]}/{cls}" for cls, spec in objects.items())
    fail(f"--object '{which}': not in the objects of {config} ({known})")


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
    cls, (name, dims, mass, friction) = find_object(load_objects(args.config), args.object, args.config)
    task.object.name = name
    task.object.class_name = cls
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
        print(status_line(s), flush=True)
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


def status_line(s, with_task=False):
    head = f"task {s.task_id} " if with_task else ""
    return (f"{head}[{s.state:<10}] {s.message}  ({s.actions_done} actions, {s.replans} replans, "
            f"{s.distance:.3f} m to go)")


def cmd_watch(args):
    """Prints the status of a live task (--task-id) until it ends, or every task's until the
    timeout. A task already finished before watch started is not heard: LCM keeps no history."""
    lc = connect(args.lcm_url)
    end = {}

    def on_status(_channel, data):
        try:
            s = pushgrasp.exec_status_t.decode(data)
        except Exception:  # a message that does not decode: not ours, skipped
            return
        if args.task_id is not None and s.task_id != args.task_id:
            return
        if s.state not in STATES:
            return
        print(status_line(s, with_task=args.task_id is None), flush=True)
        if args.task_id is not None and s.state in ("reached", "failed"):
            end["state"] = s.state

    lc.subscribe("PUSHGRASP_EXEC_STATUS", on_status)
    deadline = time.time() + args.timeout
    while time.time() < deadline and "state" not in end:
        handle(lc, 0.2)
    if args.task_id is None:
        return 0
    if "state" not in end:
        sys.stderr.write(f"error: task {args.task_id} did not end within {args.timeout:g} s\n")
        return 1
    return 0 if end["state"] == "reached" else 1


def cmd_objects(args):
    for cls, (name, dims, mass, friction) in load_objects(args.config).items():
        print(f"{cls}  {name:<14} {dims[0]:.3f} x {dims[1]:.3f} x {dims[2]:.3f} m  {mass:.3f} kg  friction {friction:g}")
    return 0


def positive_seconds(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number of seconds")
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"'{text}': expected seconds > 0")
    return v


def id_number(text):
    if not text.isdigit() or len(text) > 19 or int(text) >= 2 ** 63:
        raise argparse.ArgumentTypeError(f"'{text}': expected an integer 0..2^63-1")
    return int(text)


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, as every pushgrasp command
        fail(f"{message} (try --help)")


def main(argv=None):
    p = Parser(description=__doc__.split("\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter,
               epilog=__doc__.split("\n", 2)[2])
    # global options, accepted before or after the command
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--lcm-url", default=argparse.SUPPRESS,
                        help=f"LCM URL, ttl=0 only (default: $PUSHGRASP_LCM_URL, else {DEFAULT_URL})")
    common.add_argument("--config", default=argparse.SUPPRESS,
                        help="top-level config whose objects.yaml gives the object "
                             f"(default: $PUSHGRASP_CONFIG, else {os.path.relpath(DEFAULT_CONFIG)})")
    for a in common._actions:
        p._add_action(a)
    sub = p.add_subparsers(dest="cmd", metavar="COMMAND", parser_class=Parser)
    t = sub.add_parser("task", parents=[common], help="send a task and follow its status to the end",
                       description="Sends a task on PUSHGRASP_TASK (again every 3 s until the executor answers) "
                                   "and prints its status until it is reached (exit 0) or fails (exit 1).")
    t.add_argument("--start", required=True, help="start pose X,Y,ORI (metres; index 0..71 or a:b:g degrees)")
    t.add_argument("--goal", required=True, help="goal pose X,Y,ORI")
    t.add_argument("--object", default="SSL", help="object class (SSL) or name (glue_stick) in objects.yaml "
                                                   "(default: %(default)s)")
    t.add_argument("--task-id", type=id_number, default=1, help="task id (default: %(default)s)")
    t.add_argument("--seed", type=id_number, default=1, help="seed of planning, sensing and simulation "
                                                             "(default: %(default)s)")
    t.add_argument("--mode", default="mixed", choices=["push", "grasp", "mixed"],
                   help="planner mode (default: %(default)s; push with --rule paper is the paper's experiment)")
    t.add_argument("--rule", default="ours", choices=["paper", "ours"],
                   help="action rule: ours (expected progress) or paper's (default: %(default)s)")
    t.add_argument("--engine", default="bullet", choices=["bullet", "ode"],
                   help="physics engine of the simulated robot (default: %(default)s)")
    t.add_argument("--no-replan", action="store_true", help="execute the first plan open-loop")
    t.add_argument("--timeout", type=positive_seconds, default=120,
                   help="give up after this many seconds, exit 1 (default: %(default)s)")
    w = sub.add_parser("wait", parents=[common], help="wait for the services' heartbeats",
                       description="Waits until every named process has sent its heartbeat (exit 0), "
                                   "or the timeout (exit 1).")
    w.add_argument("services", nargs="+", metavar="PROCESS",
                   help="process names as in their heartbeats: pushgrasp-plan, pushgrasp-exec, pushgrasp-learn, "
                        "pushgrasp-sim")
    w.add_argument("--timeout", type=positive_seconds, default=30, help="seconds (default: %(default)s)")
    wa = sub.add_parser("watch", parents=[common], help="print a live task's status until it ends",
                        description="Prints PUSHGRASP_EXEC_STATUS as it arrives. With --task-id: that task "
                                    "until it is reached (exit 0) or fails (exit 1); without: every task's "
                                    "until the timeout (exit 0).")
    wa.add_argument("--task-id", type=id_number, default=None, help="only this task, and stop when it ends")
    wa.add_argument("--timeout", type=positive_seconds, default=60, help="seconds (default: %(default)s)")
    o = sub.add_parser("objects", parents=[common], help="list the objects of objects.yaml as tasks send them",
                       description="Prints class, name, sides (sorted, m), mass and friction of each object.")
    del o
    args = p.parse_args(argv)
    if args.cmd is None:
        fail("a command is required: task, wait, watch or objects (try --help)")
    if not hasattr(args, "lcm_url"):
        args.lcm_url = os.environ.get("PUSHGRASP_LCM_URL") or DEFAULT_URL
    if not hasattr(args, "config"):
        args.config = os.environ.get("PUSHGRASP_CONFIG") or DEFAULT_CONFIG
    return {"task": cmd_task, "wait": cmd_wait, "watch": cmd_watch, "objects": cmd_objects}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())

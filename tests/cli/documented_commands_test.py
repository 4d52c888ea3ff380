#!/usr/bin/env python3
"""Every command the README shows (its ```sh blocks and the commands in its running text) and
every example in any --help (each app and subcommand, the tools/ scripts, the Python client) is
run on the demo's data, as printed, and must succeed.

  documented_commands_test.py [--list] [REGEX]

The commands are read from the files and from the programs' own --help at run time; none is
copied here. In running text a command is a `...` span that starts with a script of tools/, or
with a program taking a subcommand (an app, the client, tools/cluster/submit) and has words after
the subcommand; a name in passing (`pushgrasp-report run`) or a synopsis (FILE, DIR, K/N, [..],
a|b, ...) is not run. They run from a folder laid out like the checkout after `tools/demo` (tools/,
config/, build/bin and the demo's build/data, made by running tools/demo --no-build into it),
with build/bin first on PATH and a private LCM port. A few kinds need more than a shell:
  serve             started, must send its heartbeat, then SIGTERM: must exit 0
  watch             (the client's, pushgrasp-report's) started just before the next client task,
                    against the demo's services: must end by itself, exit 0
  tools/demo        is the fixture itself (run with --no-build: the suite must not rebuild);
                    with other options (--engine=ode, --world=lcm, ...) run again with --no-build,
                    after every other command: must exit 0 and say its outcome
  tools/fuzz SECONDS   run with --fuzz only (the ctest test documented_fuzz), from the checkout,
                    its clang tree in the build folder (build/fuzz-tree), at the seconds per target of
                    the small-size block's `tools/fuzz N`: must exit 0 with every target clean
  tools/test        the suite itself: not run from inside it
  tools/lcm-spy     needs a display: must refuse in one error line, exit 2
  tools/cluster/submit   run with --dry-run --run-dir (a real submission: ctest cluster_slurm)
  tools/cluster/local-slurm   starts a cluster (ctest cluster_slurm): not run here
Long commands (benchmarks, the builds of every class) run at the small sizes README.md shows for
them: its ```sh block after the line "At small sizes" holds one command per app and subcommand,
and a documented command of that app and subcommand runs with each option of that line set to
its value there (added when absent, every other occurrence replaced).
Commands run side by side, as many as the machine has cores: each starts once every earlier
command it shares a file or folder with has ended, when one of them writes it (--out, --out-dir,
`>`, shard files; the default map and models for the commands that write them without --out);
a service started for its heartbeat gets a private LCM port; the client's commands and the
watches run one after another against the demo's services.
--list prints the commands, what is done with each and what it waits for; REGEX runs only the
matching ones; --fuzz runs the tools/fuzz commands only (they need no demo data), which the run
without it leaves to that one.
"""
import os
import re
import resource
import select
import shlex
import shutil
import fnmatch
import hashlib
import signal
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.environ["PUSHGRASP_SOURCE_DIR"]
BIN = os.environ["PUSHGRASP_BIN_DIR"]
BUILD = os.path.dirname(BIN)
sys.path.insert(0, os.environ["PUSHGRASP_PYTHON_TYPES"])
import lcm  # noqa: E402
import pushgrasp  # noqa: E402

PORT = 7300 + (os.getpid() * 11) % 400
URL = f"udpm://239.255.76.67:{PORT}?ttl=0"
WORKERS = max(1, os.cpu_count() or 1)
CLIENT = "tools/python/pushgrasp_client.py"
START = time.time()


def placeholder(words):
    """A synopsis line (tools/demo [--engine=bullet|ode]), not a command to run."""
    return any(re.search(r"[\[\]|<]|\.\.\.", w) for w in words if w != ">")


def split_commands(line):
    """Commands in one line of text: up to a `#` comment, split on ' ; '."""
    line = re.split(r"\s+#\s", line, maxsplit=1)[0]
    line = re.sub(r"\s+\([^()]*\)\s*$", "", line).strip()  # "cmd  (paper: 18,420 s)": a remark
    return [c.strip() for c in line.split(" ; ") if c.strip()]


SMALL_MARK = "At small sizes"


def readme_commands(small=False):
    """The commands of README.md's ```sh blocks; `small`: only those of the block whose
    preceding paragraph starts with SMALL_MARK."""
    out, block, paragraph, in_small, fresh = [], None, "", False, True
    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if line.startswith("```"):
                if block is None:
                    block, in_small = line[3:].strip(), paragraph.startswith(SMALL_MARK)
                else:
                    block, in_small = None, False
                continue
            if block is None:  # the last paragraph before a block
                if line.strip():
                    paragraph = line.strip() if fresh else paragraph + " " + line.strip()
                fresh = not line.strip()
                continue
            if block == "sh" and line.strip() and not line.lstrip().startswith("#") and in_small >= small:
                out += [(f"README.md:{n}", c) for c in split_commands(line)]
    return out


def runnable(words):
    """A command in running text: a script of tools/, or a program that takes a subcommand (an
    app, the client, tools/cluster/submit) with words after its subcommand;
    not an app or subcommand named in passing (`pushgrasp-plan`, `pushgrasp-report run`), a
    synopsis (`pushgrasp-learn experience FILE --model BASE`) or a file (`tools/cmake/...`)."""
    takes_subcommand = words[0].startswith("pushgrasp-") or words[0] in (CLIENT, "tools/cluster/submit")
    if placeholder(words) or takes_subcommand and len(words) < 3:
        return False  # `pushgrasp-report run`, `pushgrasp-plan serve`: a subcommand named in passing
    if any(re.fullmatch(r"[A-Z][A-Z0-9_]*(\.\w+)?|\w*K/N\w*", w) and words[i] not in ("--class", "--object")
           for i, w in enumerate(words[1:])):
        return False  # FILE, DIR, RESULT.json, K/N: to be filled in (an object class, --class SSL, is a value)
    first = words[0]
    if first.startswith("pushgrasp-"):
        return os.path.exists(os.path.join(BIN, first))
    path = os.path.join(ROOT, first)
    return (first.startswith("tools/") and os.path.isfile(path) and os.access(path, os.X_OK)) or first == CLIENT


def readme_inline_commands():
    """The commands written in README.md's running text: `...` spans outside the code blocks (a
    span may cross a line break), each where it starts."""
    out, para = [], []  # para: (line number, text) of the current paragraph
    fenced = False

    def flush():
        joined, starts = "", []
        for n, text in para:
            starts.append((len(joined), n))
            joined += text + " "
        for m in re.finditer(r"(?<!`)`([^`]+)`(?!`)", joined):
            try:
                words = shlex.split(m.group(1))
            except ValueError:
                continue
            if runnable(words):
                line = max(n for offset, n in starts if offset <= m.start())
                out.append((f"README.md:{line}", " ".join(words)))
        para.clear()

    with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if line.startswith("```"):
                fenced = not fenced
                flush()
            elif not fenced and line.strip() and not line.lstrip().startswith("|"):
                para.append((n, line.strip()))
            elif not fenced:
                flush()
    flush()
    return out


def app_and_sub(words, subs):
    """(app, its subcommand) of a command: the first word that is one of the app's subcommands."""
    app = os.path.basename(words[0])
    return app, next((w for w in words[1:] if w in subs.get(app, ())), None)


def options_of(words):
    """[(option, value or None)] of a command line: a value is the next word when it is no option."""
    out, i = [], 0
    while i < len(words):
        w = words[i]
        if w.startswith("--") and i + 1 < len(words) and not words[i + 1].startswith("-"):
            out.append((w, words[i + 1]))
            i += 2
            continue
        if w.startswith("--"):
            out.append((w, None))
        i += 1
    return out


def small_sizes(subs):
    """{(app, subcommand): [(option, value)]} from README.md's small-size block."""
    out = {}
    for where, cmd in readme_commands(small=True):
        words = shlex.split(cmd)
        if words[0] == "tools/fuzz":
            if len(words) != 2 or not words[1].isdigit() or ("tools/fuzz", None) in out:
                raise SystemExit(f"FAIL {where}: '{cmd}': the fuzz run's small size is one line 'tools/fuzz SECONDS'")
            out[("tools/fuzz", None)] = int(words[1])
            continue
        key = app_and_sub(words, subs)
        if key[1] is None or key in out:
            raise SystemExit(f"FAIL {where}: '{cmd}': a small size needs one line per app and subcommand")
        out[key] = [o for o in options_of(words[words.index(key[1]) + 1:]) if o[0] != "--out"]
    if not out:
        raise SystemExit(f"FAIL README.md: no ```sh block after a paragraph starting '{SMALL_MARK}'")
    return out


def at_small_size(cmd, subs, small):
    """`cmd` with the options of its app and subcommand's small size set (README.md)."""
    try:
        words = shlex.split(cmd)
    except ValueError:
        return cmd
    if not words or "|" in words or ">" in words and words.index(">") < 2:
        return cmd
    if words[0] == "tools/fuzz" and ("tools/fuzz", None) in small and not {"-h", "--help"} & set(words) \
            and not placeholder(words):
        rest = words[2:] if len(words) > 1 and words[1].isdigit() else words[1:]
        return shlex.join(["tools/fuzz", str(small[("tools/fuzz", None)])] + rest)
    key = app_and_sub(words, subs)
    if key not in small:
        return cmd
    tail = words[:]
    redirect = []
    if ">" in tail:
        redirect = tail[tail.index(">"):]
        tail = tail[:tail.index(">")]
    for opt, val in small[key]:
        kept, i = [], 0
        while i < len(tail):
            if tail[i] == opt:
                i += 1 if val is None else 2
                continue
            kept.append(tail[i])
            i += 1
        tail = kept + ([opt] if val is None else [opt, val])
    return " ".join(shlex.quote(w) for w in tail) + ("" if not redirect else " " + " ".join(redirect))


def help_text(argv):
    r = subprocess.run(argv, capture_output=True, text=True, cwd=ROOT, timeout=60)
    if r.returncode != 0:
        raise SystemExit(f"FAIL {' '.join(argv)}: exit {r.returncode}: {r.stderr.strip()}")
    return r.stdout


def subcommands(text):
    """CLI11's SUBCOMMANDS: section, or argparse's {a,b} / COMMAND list."""
    subs, inside = [], False
    for line in text.splitlines():
        if line.strip().upper() == "SUBCOMMANDS:":
            inside = True
            continue
        if inside:
            m = re.match(r"^  ([a-z][a-z0-9-]*)\s", line)
            if m:
                subs.append(m.group(1))
            elif line.strip() and not line.startswith(" "):
                inside = False
    return subs


def examples(where, text, prefixes):
    out = []
    for line in text.splitlines():
        s = re.sub(r"^\s*(Examples?:)?\s*", "", line)
        first = s.split(" ", 1)[0]
        if any(first.startswith(p) for p in prefixes) and not first.endswith(":"):
            out += [(where, c) for c in split_commands(s)]
    return out


def help_commands(subs):
    """The examples of every --help; fills `subs` with each app's subcommands."""
    out = []
    apps = sorted(f for f in os.listdir(BIN) if f.startswith("pushgrasp-"))
    for app in apps:
        top = help_text([os.path.join(BIN, app), "--help"])
        out += examples(f"{app} --help", top, ("pushgrasp-", "tools/"))
        subs[app] = subcommands(top)
        for sub in subs[app]:
            out += examples(f"{app} {sub} --help", help_text([os.path.join(BIN, app), sub, "--help"]),
                            ("pushgrasp-", "tools/"))
    scripts = ["tools/demo", "tools/test", "tools/bootstrap", "tools/fuzz", "tools/lcm-spy",
               "tools/cluster/submit", "tools/cluster/local-slurm"]
    for s in scripts:
        if os.path.exists(os.path.join(ROOT, s)):
            out += examples(f"{s} --help", help_text([os.path.join(ROOT, s), "--help"]), ("tools/", "pushgrasp-"))
    py = os.path.join(ROOT, ".venv", "bin", "python")
    top = help_text([py, os.path.join(ROOT, CLIENT), "--help"])
    out += [(w, CLIENT + c[len("pushgrasp_client.py"):]) for w, c in
            examples(f"{CLIENT} --help", top, ("pushgrasp_client.py",))]
    return out


class Tree:
    """A folder laid out like the checkout after tools/demo: the sources and binaries linked,
    build/data the demo's own."""

    def __init__(self, reuse=None):
        """`reuse`: a tree made before (while changing this test: $PUSHGRASP_COMMANDS_TREE)."""
        self.dir = reuse or tempfile.mkdtemp(prefix="pushgrasp-commands-")
        self.data = os.path.join(self.dir, "build", "data")
        env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "PUSHGRASP_CONFIG")}
        env.update(PATH=os.path.join(self.dir, "build", "bin") + os.pathsep + env.get("PATH", ""),
                   PUSHGRASP_DATA_DIR=self.data, PUSHGRASP_LCM_URL=URL, PUSHGRASP_BUILD_DIR="build")
        self.env = env
        if reuse:
            return
        for name in ("tools", "config", ".venv", "lcmtypes", "README.md"):
            os.symlink(os.path.join(ROOT, name), os.path.join(self.dir, name))
        os.makedirs(os.path.join(self.dir, "build", "data"))
        for name in ("bin", "python", "share", "java"):
            os.symlink(os.path.join(BUILD, name), os.path.join(self.dir, "build", name))

    def share_model(self):
        """The SSL model the system tests' fixture learned ($PUSHGRASP_TEST_DATA) is the one
        tools/demo learns (learn all --class SSL, Bullet, the same seed): placed in the demo's data
        with the cache key tools/demo computes for it (its inputs hashed: learner, objects and table
        config and the learner's binary), the demo uses it instead of learning it again. With
        another key the demo learns it, as it would anyway."""
        shared = os.path.join(os.environ.get("PUSHGRASP_TEST_DATA", ""), "SSL.pgmodel")
        if not os.environ.get("PUSHGRASP_TEST_DATA") or not os.path.exists(shared):
            return False
        inputs = [os.path.join(ROOT, "config", f) for f in ("learner.yaml", "objects.yaml", "table.yaml")]
        digest = hashlib.sha256()
        for f in inputs + [os.path.join(BIN, "pushgrasp-learn")]:
            with open(f, "rb") as fh:
                digest.update(fh.read())
        models = os.path.join(self.data, "models")
        os.makedirs(models, exist_ok=True)
        shutil.copyfile(shared, os.path.join(models, "SSL.pgmodel"))
        with open(os.path.join(models, "SSL.pgmodel.key"), "w") as f:
            f.write(digest.hexdigest()[:16] + "-bullet\n")
        return True

    def demo(self):
        t0 = time.time()
        shared = self.share_model()
        r = subprocess.run(["tools/demo", "--no-build"], cwd=self.dir, env=self.env, capture_output=True,
                           text=True, timeout=900)
        if r.returncode != 0 or "outcome: REACHED" not in r.stdout:
            raise SystemExit(f"FAIL fixture tools/demo --no-build: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
        reused = "cached: " in r.stdout.split("== SSL", 1)[-1].split("==", 1)[0]
        print(f"fixture: tools/demo --no-build: {time.time() - t0:.0f} s, the goal reached"
              + (", the system tests' SSL model reused" if shared and reused else
                 ", the SSL model learned" + (" (the system tests' one had another key)" if shared else "")), flush=True)


def heartbeat_of(proc, name, seconds, url=URL):
    """True when `name`'s heartbeat arrives on `url` while `proc` runs."""
    lc = lcm.LCM(url)
    seen = []

    def on_beat(_c, data):
        try:
            if pushgrasp.heartbeat_t.decode(data).process == name:
                seen.append(1)
        except Exception:
            pass

    lc.subscribe("PUSHGRASP_HEARTBEAT", on_beat)
    deadline = time.time() + seconds
    while time.time() < deadline and not seen and proc.poll() is None:
        if select.select([lc.fileno()], [], [], 0.2)[0]:
            lc.handle()
    return bool(seen)


def kind(cmd):
    try:
        words = shlex.split(cmd)
    except ValueError:
        return "unparsable"
    if placeholder(words):
        return "synopsis"
    if words[0] == "tools/demo":
        return "fixture" if all(w == "--no-build" for w in words[1:]) else "demo"
    if words[0] == "tools/fuzz" and not {"-h", "--help"} & set(words):
        return "fuzz"
    if words[0] == "tools/test":
        return "suite"
    if words[0] == "tools/lcm-spy" and "--check" not in words:
        return "display"
    if words[0] == "tools/cluster/local-slurm":
        return "cluster"
    if words[0] == "tools/cluster/submit":
        return "submit"
    if words[0].startswith("pushgrasp-") and ("serve" in words or len(words) == 1):  # pushgrasp-sim alone serves
        return "serve"
    if (words[0] == CLIENT or words[0] == "pushgrasp-report") and "watch" in words:
        return "watch"
    if words[0] == CLIENT and "task" in words:
        return "task"
    return "run"


class Services:
    """The demo's services (planner, executor, learner) for the client's commands; a client
    `watch` runs beside the tasks that follow it."""

    def __init__(self, tree):
        self.tree = tree
        self.procs = []
        self.watches = []
        self.pending = []  # watches shown, started before the next task

    def start(self):
        if self.procs:
            return
        d = self.tree.data
        logs = open(os.path.join(self.tree.dir, "services.log"), "a")
        for argv in (["pushgrasp-plan", "serve", "--map", f"{d}/iCubLisboa01.pgmap", "--model", f"{d}/models/SSL.pgmodel"],
                     ["pushgrasp-learn", "serve", "--model", f"{d}/models/SSL.pgmodel", "--out-dir", f"{d}/models/live"],
                     ["pushgrasp-exec", "serve", "--experience", f"{d}/runs/experience-commands.lcmlog"]):
            self.procs.append(subprocess.Popen(argv, cwd=self.tree.dir, env=self.tree.env, stdout=logs, stderr=logs))
        for p, name in zip(self.procs, ("pushgrasp-plan", "pushgrasp-learn", "pushgrasp-exec")):
            if not heartbeat_of(p, name, 60):
                raise SystemExit(f"FAIL services: no heartbeat from {name} (see {self.tree.dir}/services.log)")

    def watch(self, cmd):
        """Started just before the next task (start_watches), so that its --timeout covers the
        tasks, not the unrelated commands scheduled in between."""
        self.pending.append(cmd)

    def start_watches(self):
        self.start()
        for cmd in self.pending:
            p = subprocess.Popen(["bash", "-c", cmd], cwd=self.tree.dir, env=self.tree.env, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True)
            self.watches.append((cmd, p, time.time()))
        if self.pending:
            time.sleep(0.5)  # subscribed before the task is sent
        self.pending = []

    def finish_watches(self):
        """Each watch must end by itself, exit 0, having printed a status line."""
        self.start_watches()  # a watch no task followed still runs, and fails at its timeout
        results = []
        for cmd, p, t0 in self.watches:
            try:
                out, err = p.communicate(timeout=400)
            except subprocess.TimeoutExpired:
                p.kill()
                out, err = p.communicate()
                results.append((cmd, False, f"did not end\n{out}{err}"))
                continue
            ok = p.returncode == 0 and ("[" in out or not cmd.startswith(CLIENT))
            results.append((cmd, ok, f"exit {p.returncode}, {len(out.splitlines())} lines, "
                                     f"{time.time() - t0:.1f} s" + ("" if ok else f"\n{out}{err}")))
        self.watches = []
        return results

    def stop(self):
        for p in self.procs:
            p.send_signal(signal.SIGTERM)
        for p in self.procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
        self.procs = []


def run(tree, services, where, cmd, n):
    k = kind(cmd)
    t0 = time.time()
    env = tree.env
    if k == "unparsable":
        return False, "not a shell command (unbalanced quotes)"
    if k in ("synopsis", "suite", "cluster"):
        return True, {"synopsis": "a synopsis, not a command", "suite": "the suite itself",
                      "cluster": "starts a Slurm cluster: ctest cluster_slurm"}[k]
    if k == "fuzz":
        return run_fuzz(cmd, env)
    if k == "fixture":
        return True, "run as the fixture (--no-build)"
    if k == "demo":  # the demo with other options: run again on the fixture's build, as shown
        words = shlex.split(cmd)
        cmd = shlex.join(words[:1] + ["--no-build"] + [w for w in words[1:] if w != "--no-build"])
        code, out, err, cpu = shell(cmd, tree.dir, env, 900)
        outcome = next((l for l in out.splitlines() if l.startswith("outcome:")), None)
        # the system ran end to end: the task was planned and at least one action executed (a task
        # the world refuses, say a sim in another engine than the task's, executes none)
        if code != 0 or outcome is None or "[executing ]" not in out:
            return False, f"exit {code}\n{out[-3000:]}\n{err[-3000:]}"
        return True, f"{outcome}; {time.time() - t0:.1f} s wall, {cpu:.1f} s CPU"
    if k == "submit":
        words = shlex.split(cmd)
        words[2:2] = ["--dry-run", "--run-dir", os.path.join(tree.dir, f"slurm-{n}")]
        cmd = shlex.join(words)
    if k == "serve":
        words = shlex.split(cmd)
        # a port of its own: the heartbeat seen is this process's, not the demo services'
        url = next((words[i + 1] for i, w in enumerate(words[:-1]) if w == "--lcm-url"),
                   f"udpm://239.255.76.67:{PORT + 400 + n % 100}?ttl=0")
        env = dict(env, PUSHGRASP_LCM_URL=url)
        p = subprocess.Popen(words, cwd=tree.dir, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        ok = heartbeat_of(p, words[0], 60, url)
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
        try:
            out, _ = p.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            out, _ = p.communicate()
            return False, f"did not stop on SIGTERM\n{out}"
        if not ok or p.returncode != 0:
            return False, f"heartbeat {'seen' if ok else 'never seen'}, exit {p.returncode}\n{out}"
        return True, f"served (heartbeat), stopped cleanly, {time.time() - t0:.1f} s"
    if k == "watch":
        services.watch(cmd)
        return True, "started beside the tasks that follow (result below)"
    if k == "task" or (words0(cmd) == CLIENT and "wait" in cmd.split()):
        services.start_watches()
    code, out, err, cpu = shell(cmd, tree.dir, env, 900)
    if k == "display":
        lines = err.strip().splitlines()
        ok = code == 2 and len(lines) == 1 and lines[0].startswith("error:") and "display" in lines[0]
        return ok, f"no display: exit {code}, {lines[:1]}"
    if code != 0:
        return False, f"exit {code}\n{out[-3000:]}\n{err[-3000:]}"
    return True, f"{time.time() - t0:.1f} s wall, {cpu:.1f} s CPU"


DATA = "build/data"
# what a command reads without naming it: the config's default map and models (and config/)
DEFAULT_READS = (f"{DATA}/iCubLisboa01.pgmap", f"{DATA}/models")
OUT_OPTIONS = ("--out", "--out-dir")


def pathlike(word):
    """A word naming a file or folder: a path, a file name with an extension, or a glob of one."""
    return ("/" in word or re.search(r"\.[A-Za-z][\w*]*$", word)) and not word.startswith("-") and "://" not in word


def norm(path):
    path = path.rstrip("/") or "/"
    return path[2:] if path.startswith("./") else path


def files_of(cmd):
    """(reads, writes): the files and folders a command touches, as far as its words say. A value of
    --out/--out-dir or after `>` is written (with --shard K/N also its .shardKofN name); every
    other path is read; a pushgrasp command also reads the default map and models, and writes
    them when it builds or learns without --out. Lanes: one service started at a time (its
    heartbeat), the demo's services used by one command at a time."""
    try:
        words = shlex.split(cmd)
    except ValueError:
        return set(), set()
    k = kind(cmd)
    reads, writes = set(), set()
    if k == "serve":
        writes.add("lane:serve")
    if k in ("watch", "task") or words[0] == CLIENT:
        writes.add("lane:services")
    shard = next((words[i + 1] for i, w in enumerate(words[:-1]) if w == "--shard"), None)
    i = 1
    while i < len(words):
        w = words[i]
        if (w in OUT_OPTIONS or w == ">") and i + 1 < len(words):
            out = norm(words[i + 1])
            writes.add(out)
            if shard and re.fullmatch(r"\d+/\d+", shard):
                stem, ext = os.path.splitext(out)
                k_, n_ = shard.split("/")
                writes.add(f"{stem}.shard{k_}of{n_}{ext}")
            i += 2
            continue
        if pathlike(w):
            reads.add(norm(w))
        i += 1
    app = os.path.basename(words[0])
    if app.startswith("pushgrasp-") or words[0] == CLIENT or words[0].startswith("tools/"):
        reads.update(DEFAULT_READS)
    if not any(w in OUT_OPTIONS for w in words):
        if app == "pushgrasp-reach" and "build" in words:
            writes.add(f"{DATA}/{robot_name(words)}.pgmap")
        if app == "pushgrasp-learn" and any(w in ("push", "grasp", "all") for w in words):
            writes.add(DEFAULT_READS[1])
    if k == "serve" and app == "pushgrasp-exec":
        writes.add(f"{DATA}/experience.lcmlog")  # serve's default --experience
    if k in ("fixture", "demo"):
        writes.add(DATA)
    if words[0] == "tools/get-ur5":
        writes.add("config/robots/ur5")  # what its robot.yaml needs
    return reads, writes


def robot_name(words):
    """The robot of a command's --config (its map is <data_dir>/<name>.pgmap)."""
    import yaml
    config = next((words[i + 1] for i, w in enumerate(words[:-1]) if w == "--config"), "config/pushgrasp.yaml")
    try:
        with open(os.path.join(ROOT, config)) as f:
            robot = yaml.safe_load(f).get("robot", "robot.yaml")
        if isinstance(robot, str):
            with open(os.path.join(ROOT, os.path.dirname(config), robot)) as f:
                robot = yaml.safe_load(f)
        return robot.get("robot", robot)["name"]
    except (OSError, KeyError, TypeError, AttributeError, yaml.YAMLError) as e:
        raise SystemExit(f"FAIL {config}: no robot name ({e})")


def related(a, b):
    """The same file, one inside the other, or one a glob matching the other."""
    return (a == b or a.startswith(b + "/") or b.startswith(a + "/")
            or fnmatch.fnmatchcase(a, b) or fnmatch.fnmatchcase(b, a))


def conflict(x, y):
    """Two commands that must not overlap: one writes what the other reads or writes."""
    (rx, wx), (ry, wy) = x, y
    return any(related(a, b) for a in wx for b in ry | wy) or any(related(a, b) for a in rx for b in wy)


def waits_for(commands):
    """For each command, the earlier ones it must wait for."""
    toks = [files_of(cmd) for _, cmd in commands]
    return [[j for j in range(i) if conflict(toks[i], toks[j])] for i in range(len(commands))]


def schedule(commands, deps, run_one, report):
    """Runs every command once the ones it waits for have ended, at most WORKERS at a time, the
    earliest ready first; `report(i, result)` as each ends."""
    n = len(commands)
    state = ["waiting"] * n
    cond = threading.Condition()
    running = [0]

    def work(i):
        try:
            result = run_one(i)
        except Exception as e:  # a bug of this test, not of the command
            result = (False, f"{type(e).__name__}: {e}")
        with cond:
            report(i, result)
            state[i] = "done"
            running[0] -= 1
            cond.notify_all()

    with cond:
        while any(s != "done" for s in state):
            for i in range(n):
                if running[0] >= WORKERS:
                    break
                if state[i] == "waiting" and all(state[j] == "done" for j in deps[i]):
                    state[i] = "running"
                    running[0] += 1
                    threading.Thread(target=work, args=(i,), daemon=True).start()
            cond.wait()


def run_fuzz(cmd, env):
    """tools/fuzz from the checkout (it builds the checkout's sources with clang), its tree kept in
    the build folder so that a later run rebuilds only what changed: exit 0, and a table row
    saying clean for every target it ran."""
    t0 = time.time()
    env = dict(env, PUSHGRASP_FUZZ_DIR=os.path.join(BUILD, "fuzz-tree"))
    code, out, err, cpu = shell(cmd, ROOT, env, 3000)
    table = out.split("\ntarget ", 1)[-1].splitlines()[1:] if "\ntarget " in out else []
    rows = [l.split() for l in table if l.strip()]
    if code != 0 or not rows or any(r[3:4] != ["clean"] for r in rows):
        return False, f"exit {code}, {len(rows)} rows\n{out[-3000:]}\n{err[-3000:]}"
    return True, (f"{len(rows)} targets clean, {sum(int(r[1]) for r in rows if r[1].isdigit())} executions; "
                  f"{time.time() - t0:.0f} s wall, {cpu:.0f} s CPU")


def shell(cmd, cwd, env, timeout):
    """(exit code, stdout, stderr, CPU seconds of the command and its children)."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        p = subprocess.Popen(["bash", "-c", cmd], cwd=cwd, env=env, stdout=out, stderr=err, start_new_session=True)
        timer = threading.Timer(timeout, lambda: os.killpg(p.pid, signal.SIGKILL))
        timer.start()
        _, status, usage = os.wait4(p.pid, 0)
        timer.cancel()
        p.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        return (p.returncode, out.read().decode(errors="replace"), err.read().decode(errors="replace"),
                usage.ru_utime + usage.ru_stime)


def cpu_seconds():
    """CPU time of the children waited for so far."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def words0(cmd):
    return cmd.split(" ", 1)[0]


def main():
    args = sys.argv[1:]
    listing = "--list" in args
    fuzz_only = "--fuzz" in args
    args = [a for a in args if a not in ("--list", "--fuzz")]
    pattern = re.compile(args[0]) if args else None
    # a subcommand's --help repeats its app's examples: each command runs once, where first shown
    subs = {}
    documented = readme_commands() + readme_inline_commands() + help_commands(subs)
    # the demo's variants rewrite build/data (its models, runs and reports): after everything else
    documented.sort(key=lambda c: kind(c[1]) == "demo")
    small = small_sizes(subs)
    seen, commands = set(), []
    for where, cmd in documented:
        cmd = at_small_size(cmd, subs, small)
        if cmd not in seen:
            seen.add(cmd)
            commands.append((where, cmd))
    if pattern:
        commands = [c for c in commands if pattern.search(c[1])]
    # the fuzz runs build and fuzz on their own (ctest documented_fuzz), the rest needs the demo's data
    commands = [c for c in commands if (kind(c[1]) == "fuzz") == fuzz_only]
    deps = waits_for(commands)
    if listing:
        for n, (where, cmd) in enumerate(commands):
            after = ",".join(str(j) for j in deps[n][-3:])
            print(f"{n:>3} {kind(cmd):<9} {where:<32} {cmd}" + (f"   [after {after}]" if after else ""))
        return 0
    if not commands:
        raise SystemExit("FAIL: no command found (the extraction is broken)")
    if fuzz_only:
        failed = 0
        for where, cmd in commands:
            ok, note = run_fuzz(cmd, os.environ)
            failed += not ok
            print(f"{'ok  ' if ok else 'FAIL'} [{where}] {cmd}: {note}", flush=True)
        print(f"{len(commands) - failed} passed, {failed} failed; {time.time() - START:.0f} s wall")
        return 1 if failed else 0
    tree = Tree(os.environ.get("PUSHGRASP_COMMANDS_TREE"))
    if not os.environ.get("PUSHGRASP_COMMANDS_TREE"):
        tree.demo()
    services = Services(tree)
    failed = 0

    def report(n, result):
        nonlocal failed
        ok, note = result
        failed += not ok
        print(f"{'ok  ' if ok else 'FAIL'} [{commands[n][0]}] {commands[n][1]}: {note}", flush=True)

    try:
        schedule(commands, deps, lambda n: run(tree, services, commands[n][0], commands[n][1], n), report)
        for cmd, ok, note in services.finish_watches():
            failed += not ok
            print(f"{'ok  ' if ok else 'FAIL'} [watch] {cmd}: {note}", flush=True)
    finally:
        services.stop()
    print(f"{len(commands) - failed} passed, {failed} failed; {time.time() - START:.0f} s wall, "
          f"{cpu_seconds():.0f} s CPU of the fixture and the commands, {WORKERS} at a time")
    if failed == 0 and not os.environ.get("PUSHGRASP_COMMANDS_TREE"):
        shutil.rmtree(tree.dir, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

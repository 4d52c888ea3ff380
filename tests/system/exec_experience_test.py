#!/usr/bin/env python3
"""pushgrasp-exec run --experience FILE: the outcomes appended as whole LCM events.

  exec_experience_test.py    (environment: PUSHGRASP_BIN_DIR, PUSHGRASP_TEST_DATA)

Case 1 run twice with the in-process planner appends each run's outcomes to one file (nothing
rewritten, events numbered on), which pushgrasp-learn experience reads in full; a file whose last
event was cut short by a writer that died is cut back before the next outcome. A symbolic link, a
FIFO, a device or a file that is not an LCM log is refused with one `error:` line and exit 2,
without blocking and leaving the target untouched.
"""
import json
import os
import stat
import subprocess
import tempfile

BIN = os.environ["PUSHGRASP_BIN_DIR"]
DATA = os.environ["PUSHGRASP_TEST_DATA"]
MODEL = os.path.join(DATA, "SSL.pgmodel")
FILES = ["--map", os.path.join(DATA, "reach.pgmap"), "--model", MODEL]
CASE1 = ["--start", "0.20,0.10,180:0:60", "--goal", "0.10,0.20,0:-90:0", "--local", *FILES]


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


def run(app, *args, ok=True):
    r = subprocess.run([os.path.join(BIN, app), *args], capture_output=True, text=True, timeout=300)
    if ok:
        check(r.returncode == 0, f"{app} {args}: exit {r.returncode}: {r.stderr[-2000:]}")
    return r


def learned(tmp, path):
    out = os.path.join(tmp, "rebuilt.pgmodel")
    r = run("pushgrasp-learn", "experience", path, "--model", MODEL, "--out", out)
    return r.stdout


def refused(args, words):
    r = run("pushgrasp-exec", *args, ok=False)
    check(r.returncode == 2 and r.stderr.startswith("error: ") and r.stderr.count("\n") == 1 and words in r.stderr,
          f"{args}: expected one error line with '{words}', got {r.returncode} {r.stderr!r}")


with tempfile.TemporaryDirectory() as tmp:
    exp = os.path.join(tmp, "experience.lcmlog")
    first = json.loads(run("pushgrasp-exec", "run", *CASE1, "--experience", exp, "--json").stdout)
    check(first["actions"] >= 1, f"no action: {first}")
    # --json lists the executed actions: one per action, each starting where the one before ended,
    # the last where the run ended
    ex = first.get("executed", [])
    check(len(ex) == first["actions"] and all(e["type"] in ("push", "grasp") for e in ex), f"executed: {first}")
    check(bool(ex) and all(ex[i + 1]["before"] == ex[i]["observed"] for i in range(len(ex) - 1))
          and ex[-1]["observed"] == first["final"],
          f"executed actions do not chain from the start to the final pose: {ex}")
    size1 = os.path.getsize(exp)
    bytes1 = open(exp, "rb").read()
    run("pushgrasp-exec", "run", *CASE1, "--experience", exp, "--json")
    bytes2 = open(exp, "rb").read()
    check(len(bytes2) > size1 and bytes2[:size1] == bytes1, "the second run rewrote the first run's outcomes")
    n = 2 * first["actions"]
    check(f"{n} outcomes learned, 0 skipped" in learned(tmp, exp), f"expected {n} outcomes: {learned(tmp, exp)}")

    # a writer that died mid-event: the cut-short tail goes before the next outcome is appended
    with open(exp, "ab") as f:
        f.write(bytes1[:40])
    run("pushgrasp-exec", "run", *CASE1, "--experience", exp, "--json")
    n += first["actions"]
    out = learned(tmp, exp)
    check(f"{n} outcomes learned, 0 skipped" in out and "cut short" not in out, f"after a cut-short tail: {out}")

    # refusals: nothing written, nothing blocked
    text = os.path.join(tmp, "notes.txt")
    open(text, "w").write("precious\n")
    link = os.path.join(tmp, "link.lcmlog")
    os.symlink(text, link)
    refused(["run", *CASE1, "--experience", link], "symbolic link")
    fifo = os.path.join(tmp, "fifo.lcmlog")
    os.mkfifo(fifo)
    refused(["run", *CASE1, "--experience", fifo], "not a regular file")
    refused(["run", *CASE1, "--experience", "/dev/null"], "not a regular file")
    refused(["run", *CASE1, "--experience", text], "not an LCM log")
    check(open(text).read() == "precious\n", "the text file was changed")
    check(stat.S_ISFIFO(os.stat(fifo).st_mode), "the FIFO was replaced")
print("exec experience: ok")

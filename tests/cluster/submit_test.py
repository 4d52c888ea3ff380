#!/usr/bin/env python3
"""tools/cluster/submit --dry-run: the job scripts it would submit, and its refusals.

  submit_test.py    (needs no Slurm: --dry-run submits nothing)

For map, learn (push and all) and bench, the array script must run one shard per task with
--shard $SLURM_ARRAY_TASK_ID/N of this checkout's binaries, the merge script must join exactly the
N shard files into the requested output, both must carry the partition, time limit and CPUs, and
the merge must be submitted with --dependency=afterok on the array job. Bad usage must give one
`error:` line and exit 2. The generated scripts must be valid bash (bash -n).
"""
import os
import re
import subprocess
import sys
import tempfile

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SUBMIT = os.path.join(SOURCE, "tools", "cluster", "submit")


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


def run(*args, env=None):
    return subprocess.run([SUBMIT, *args], capture_output=True, text=True, timeout=60, cwd=tmp,
                          env={**os.environ, **(env or {})})


def scripts(out):
    """{'array': text, 'merge': text, 'commands': [...]} from a --dry-run output."""
    parts = re.split(r"^# (\S+/(array|merge)\.sbatch)\n", out, flags=re.M)
    found = {}
    for i in range(1, len(parts), 3):
        found[parts[i + 1]] = parts[i + 2].split("\n# submitted with:")[0]
    found["commands"] = out.split("# submitted with:\n", 1)[1].strip().splitlines()
    return found


def syntax_ok(text):
    r = subprocess.run(["bash", "-n"], input=text, capture_output=True, text=True)
    return r.returncode == 0, r.stderr


with tempfile.TemporaryDirectory() as tmp:
    binary = {"map": "pushgrasp-reach", "learn": "pushgrasp-learn", "bench": "pushgrasp-exec"}
    cases = [
        ("map", ["--", "--out", "maps/icub.pgmap", "--seed", "7"], 3,
         [f"maps/slurm-map-"], ["pushgrasp-reach build --shard \"$shard\"", "--seed 7"],
         ["pushgrasp-reach merge --out " + os.path.join(tmp, "maps/icub.pgmap")] +
         [f"icub.shard{k}of3.pgmap" for k in range(3)]),
        ("learn", ["--", "push", "--class", "SSL", "--engine", "ode", "--out", "ssl.pgmodel"], 2,
         ["slurm-learn-"], ["pushgrasp-learn push --class SSL --engine ode --shard \"$shard\""],
         ["pushgrasp-learn merge --out " + os.path.join(tmp, "ssl.pgmodel"), "ssl-0of2.pgmodel", "ssl-1of2.pgmodel"]),
        ("learn", ["--", "all", "--class", "SSL", "--out-dir", "models"], 4,
         ["models/slurm-learn-"], ["pushgrasp-learn all --class SSL --shard \"$shard\"", "--out-dir"],
         ["-0of4.pgmodel", "pushgrasp-learn merge --out " + os.path.join(tmp, "models")]),
        ("bench", ["--", "--runs", "5", "--mode", "mixed", "--out", "b.json"], 5,
         ["slurm-bench-"], ["pushgrasp-exec bench --shard \"$shard\" --runs 5 --mode mixed"],
         ["pushgrasp-exec merge --out " + os.path.join(tmp, "b.json")] + [f"b.shard{k}of5.json" for k in range(5)]),
    ]
    for what, rest, n, run_dir, array_has, merge_has in cases:
        r = run(what, "--shards", str(n), "--partition", "batch", "--time", "1:30:00", "--cpus", "2", "--dry-run", *rest)
        check(r.returncode == 0, f"{what} {rest}: {r.returncode} {r.stderr}")
        s = scripts(r.stdout)
        a, m = s["array"], s["merge"]
        for text, name in ((a, "array"), (m, "merge")):
            ok, err = syntax_ok(text)
            check(ok, f"{what} {name} script is not valid bash: {err}\n{text}")
            for line in ("#SBATCH --partition=batch", "#SBATCH --time=1:30:00", "#SBATCH --cpus-per-task=2",
                         f"export PUSHGRASP_VENV={SOURCE}/.venv", f"bin={SOURCE}/build/bin",
                         f"#SBATCH --chdir={tmp}"):
                check(line in text, f"{what} {name} script lacks '{line}':\n{text}")
            check(re.search(r"^export SOURCE_DATE_EPOCH=\d+$", text, re.M), f"{what} {name}: no SOURCE_DATE_EPOCH")
            check(any(os.path.join(tmp, d) in text for d in run_dir), f"{what} {name}: run folder not under {run_dir}")
        check(f"#SBATCH --array=0-{n - 1}" in a, f"{what}: array line:\n{a}")
        check(f"shard=$SLURM_ARRAY_TASK_ID/{n}" in a, f"{what}: shard per task:\n{a}")
        for piece in array_has:
            check(piece in a, f"{what}: array script lacks '{piece}':\n{a}")
        check("--array" not in m and "$SLURM_ARRAY_TASK_ID" not in m, f"{what}: the merge is not an array:\n{m}")
        for piece in merge_has:
            check(piece in m, f"{what}: merge script lacks '{piece}':\n{m}")
        check(a.count("--shard ") == 1 and "--shard 0/" not in a, f"{what}: one --shard, set per task:\n{a}")
        check(len(s["commands"]) == 2 and s["commands"][0].startswith("sbatch --parsable ") and
              s["commands"][0].endswith("/array.sbatch"), f"{what}: array command {s['commands']}")
        check("--dependency=afterok:ARRAY_JOB_ID" in s["commands"][1] and "--kill-on-invalid-dep=yes" in s["commands"][1]
              and s["commands"][1].endswith("/merge.sbatch"), f"{what}: merge command {s['commands']}")
        if what in ("map", "learn"):
            check("--threads \"$SLURM_CPUS_PER_TASK\"" in a, f"{what}: threads follow the task's CPUs:\n{a}")
        check(not os.path.exists(os.path.join(tmp, "maps")) and not any(
            e.startswith("slurm-") for e in os.listdir(tmp)), f"{what}: --dry-run wrote files: {os.listdir(tmp)}")

    # the creation time of the tasks follows SOURCE_DATE_EPOCH when it is set
    r = run("map", "--dry-run", "--", "--out", "m.pgmap", env={"SOURCE_DATE_EPOCH": "1700000000"})
    check(r.returncode == 0 and r.stdout.count("export SOURCE_DATE_EPOCH=1700000000\n") == 2, r.stdout)
    # the default shard count and the default map path of the default config
    r = run("map", "--dry-run")
    check(r.returncode == 0 and "#SBATCH --array=0-3" in r.stdout and
          f"merge --out {SOURCE}/build/data/iCubLisboa01.pgmap" in r.stdout, f"defaults: {r.stdout}")
    # --help teaches: usage, every option, examples
    r = run("--help")
    check(r.returncode == 0 and all(w in r.stdout for w in ("--shards N", "--partition P", "--time T", "--dry-run",
                                                            "--wait", "Examples:", "afterok")), r.stdout)

    # refusals: one line, exit 2
    bad = [
        ([], "map, learn or bench"),
        (["fly"], "unknown work 'fly'"),
        (["map", "--shards", "1", "--dry-run"], "--shards"),
        (["map", "--shards", "x", "--dry-run"], "--shards"),
        (["map", "--cpus", "0", "--dry-run"], "--cpus"),
        (["map", "--time", "soon", "--dry-run"], "--time"),
        (["map", "--partition", "a;b", "--dry-run"], "--partition"),
        (["map", "--bogus"], "unknown option '--bogus'"),
        (["map", "--dry-run", "--", "--shard", "0/2", "--out", "m.pgmap"], "--shard is set per task"),
        (["map", "--dry-run", "--", "--out"], "--out needs a value"),
        (["map", "--dry-run", "--", "--config", "other.yaml"], "give --out"),
        (["learn", "--dry-run"], "push, grasp or all"),
        (["learn", "--dry-run", "--", "push", "--class", "SSL"], "give --out"),
        (["learn", "--dry-run", "--", "serve"], "expected push, grasp or all"),
        (["bench", "--dry-run", "--", "--runs", "2"], "give --out"),
        (["map", "--dry-run", "--run-dir", "with space", "--", "--out", "m.pgmap"], "without spaces"),
    ]
    r = run("map", "--dry-run", env={"SOURCE_DATE_EPOCH": "soon"})
    check(r.returncode == 2 and r.stderr.startswith("error: SOURCE_DATE_EPOCH"), f"bad epoch: {r.stderr!r}")
    for args, words in bad:
        r = run(*args)
        check(r.returncode == 2 and r.stderr.startswith("error: ") and r.stderr.count("\n") == 1 and words in r.stderr,
              f"{args}: {r.returncode} {r.stderr!r}")
print("cluster submit: ok")

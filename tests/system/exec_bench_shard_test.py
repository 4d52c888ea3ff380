#!/usr/bin/env python3
"""pushgrasp-exec bench --shard K/N and merge: the merged result equals one run, byte for byte.

  exec_bench_shard_test.py    (environment: PUSHGRASP_BIN_DIR, PUSHGRASP_TEST_DATA)

Runs a small benchmark (one run per table IV case, three random tasks, mixed mode, the RRT and the
optimal policy) on the
fixture's ubiquitous map and SSL model once in one process and once as three shards, merges the
shards (given in another order) and compares the printed JSON and the --out file with the
one-process run's: "results" and "provenance" byte for byte, "timing" (wall clock) in shape. Then merge must refuse, with one `error:` line and exit 2: a
missing shard, a shard given twice, a shard of another seed, a shard of a benchmark with other
tasks, a truncated file, a file that is not a shard, and --shard without --out. Last, two maps
written with the same SOURCE_DATE_EPOCH are the same bytes, and a SOURCE_DATE_EPOCH that is not
a number of seconds is refused.
"""
import json
import os
import subprocess
import sys
import tempfile

BIN = os.environ["PUSHGRASP_BIN_DIR"]
DATA = os.environ["PUSHGRASP_TEST_DATA"]
EXEC = os.path.join(BIN, "pushgrasp-exec")


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)


def run(*args, ok=True):
    r = subprocess.run([EXEC, *args], capture_output=True, text=True, timeout=900)
    if ok:
        check(r.returncode == 0, f"{args}: exit {r.returncode}: {r.stderr[-2000:]}")
    return r


def refused(args, words):
    r = run(*args, ok=False)
    check(r.returncode == 2 and r.stderr.startswith("error: ") and r.stderr.count("\n") == 1 and words in r.stderr,
          f"{args}: expected one error line with '{words}', got {r.returncode} {r.stderr!r}")


common = ["--runs", "1", "--random", "3", "--mode", "mixed", "--planner", "rrt,policy", "--map", os.path.join(DATA, "reach.pgmap"),
          "--model", os.path.join(DATA, "SSL.pgmodel")]
with tempfile.TemporaryDirectory() as tmp:
    one_json = run("bench", *common, "--json", "--out", os.path.join(tmp, "one.json")).stdout
    out = os.path.join(tmp, "b.json")
    shard_files = []
    for k in range(3):
        r = run("bench", *common, "--shard", f"{k}/3", "--out", out)
        shard_files.append(os.path.join(tmp, f"b.shard{k}of3.json"))
        check(os.path.exists(shard_files[-1]), f"shard {k}: {r.stdout} {os.listdir(tmp)}")
    merged_json = run("merge", "--json", "--out", out, shard_files[2], shard_files[0], shard_files[1]).stdout

    def identical_part(text):
        # the JSON text before "timing" (keys are sorted: provenance, results, timing)
        cut = text.index('"timing"')
        check(cut > 0 and set(json.loads(text)) == {"provenance", "results", "timing"}, f"top-level keys in {text[:200]}")
        return text[:cut]

    check(identical_part(merged_json) == identical_part(one_json),
          f"merged JSON differs from one run:\n{merged_json}\n---\n{one_json}")
    check(identical_part(open(out).read()) == identical_part(open(os.path.join(tmp, "one.json")).read()),
          "merged --out file differs")
    t_one, t_merged = json.loads(one_json)["timing"], json.loads(merged_json)["timing"]
    check(len(t_one) == len(t_merged) == len(json.loads(one_json)["results"]) and
          all(a["sim_time_s"] == b["sim_time_s"] and b["wall_time_s"] > 0 and b["cpu_time_s"] > 0
              for a, b in zip(t_one, t_merged)),
          f"timing: simulated time must add up to one run's, wall time be measured:\n{t_merged}\n---\n{t_one}")
    result = json.loads(one_json)
    rows = result["results"]
    check(len(rows) == 10 and {r["tasks"] for r in rows} == {"table4", "random3"} and
          sum(r["runs"] for r in rows) == 5 * (2 + 3) and sum(r["planner"] == "policy" for r in rows) == 2,
          f"rows {rows}")
    prov = result["provenance"]
    check(prov["seed"] == 1 and prov["runs"] == 1 and prov["random_tasks"] == 3 and prov["modes"] == ["mixed"] and
          len(prov["inputs"]["config_hash"]) == 16 and prov["inputs"]["map"]["robot"] == "ubiquitous" and
          prov["inputs"]["model"]["engine"] in ("bullet", "ode"), f"provenance {prov}")
    # the random tasks are drawn for the configured box and table (their footprints on the table)
    check(prov["object_dims_m"] == [0.03, 0.03, 0.1] and prov["table_m"] == [0.3, 0.3], f"provenance {prov}")
    # the table, printed by a run and by merge
    table = run("merge", *shard_files).stdout
    check(table.splitlines()[0].split()[:4] == ["tasks", "planner", "mode", "rule"] and len(table.splitlines()) == 11,
          table)
    check(prov["planners"] == ["rrt", "policy"], f"provenance {prov}")
    shard = json.load(open(shard_files[1]))
    check(shard["shard"] == "1/3" and all(r[0] % 3 == 1 for r in shard["records"]), f"shard 1/3 {shard}")

    # refusals
    refused(["merge", shard_files[0], shard_files[1]], "shard 2/3 missing")
    refused(["merge", shard_files[0], shard_files[1], shard_files[1]], "is also in")
    other = os.path.join(tmp, "other.json")
    run("bench", *common, "--seed", "2", "--shard", "2/3", "--out", other)
    refused(["merge", shard_files[0], shard_files[1], os.path.join(tmp, "other.shard2of3.json")], "another benchmark")
    rrt_only = os.path.join(tmp, "rrt.json")
    run("bench", *[a if a != "rrt,policy" else "rrt" for a in common], "--shard", "2/3", "--out", rrt_only)
    refused(["merge", shard_files[0], shard_files[1], os.path.join(tmp, "rrt.shard2of3.json")], "another benchmark")
    fewer = os.path.join(tmp, "fewer.json")
    run("bench", *[a if a != "3" else "2" for a in common], "--shard", "2/3", "--out", fewer)
    refused(["merge", shard_files[0], shard_files[1], os.path.join(tmp, "fewer.shard2of3.json")], "another benchmark")
    cut = os.path.join(tmp, "cut.json")
    open(cut, "w").write(open(shard_files[2]).read()[:100])
    refused(["merge", shard_files[0], shard_files[1], cut], "not JSON")
    refused(["merge", shard_files[0], shard_files[1], os.path.join(tmp, "one.json")], "not a bench shard file")
    forged = json.load(open(shard_files[2]))
    forged["records"] = forged["records"][1:]
    open(cut, "w").write(json.dumps(forged))
    refused(["merge", shard_files[0], shard_files[1], cut], "records")
    refused(["merge", os.path.join(tmp, "nothing.json")], "nothing.json")
    refused(["bench", *common, "--shard", "0/2"], "give --out")
    refused(["bench", *common, "--shard", "2/2", "--out", out], "shard")
    # the creation time that shards share: SOURCE_DATE_EPOCH, refused when it is not seconds
    env = {**os.environ, "SOURCE_DATE_EPOCH": "1765000000"}
    files = []
    for name in ("a.pgmap", "b.pgmap"):
        files.append(os.path.join(tmp, name))
        subprocess.run([os.path.join(BIN, "pushgrasp-reach"), "build", "--ubiquitous", "--quiet", "--out", files[-1]],
                       check=True, capture_output=True, env=env, timeout=60)
    check(open(files[0], "rb").read() == open(files[1], "rb").read(), "same SOURCE_DATE_EPOCH, different map bytes")
    env["SOURCE_DATE_EPOCH"] = "soon"
    r = subprocess.run([os.path.join(BIN, "pushgrasp-reach"), "build", "--ubiquitous", "--quiet", "--out",
                        os.path.join(tmp, "c.pgmap")], capture_output=True, text=True, env=env, timeout=60)
    check(r.returncode == 2 and r.stderr.startswith("error: SOURCE_DATE_EPOCH") and r.stderr.count("\n") == 1 and
          not os.path.exists(os.path.join(tmp, "c.pgmap")), f"bad SOURCE_DATE_EPOCH: {r.returncode} {r.stderr!r}")
print("exec bench shards: ok")

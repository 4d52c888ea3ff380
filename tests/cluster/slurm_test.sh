#!/usr/bin/env bash
# On a real single-node Slurm cluster started for this test (tools/cluster/local-slurm: munged,
# slurmctld and slurmd on localhost, torn down after whatever happens), submits a sharded map
# build, a sharded SSL learn and a sharded executed benchmark through tools/cluster/submit, waits
# for each merge job and checks that the merged file is byte-identical to one process's run with
# the same SOURCE_DATE_EPOCH. Prints the wall times of the map build (one process on every core,
# then the cluster's two shards of one CPU each, submission to merged file).
#
#   slurm_test.sh BIN_DIR      (exit 77 = skipped, with the reason: not root, Slurm missing)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)

if [ "${1:-}" != --inner ]; then
  bin=${1:?usage: slurm_test.sh BIN_DIR}
  why=$("$root/tools/cluster/local-slurm" --why-not)
  if [ -n "$why" ]; then
    echo "skipped: a local Slurm cluster cannot run here: $why"
    exit 77
  fi
  # our own deadline below ctest's, so that a hung cluster is still torn down by local-slurm
  exec timeout --signal=TERM --kill-after=20 540 "$root/tools/cluster/local-slurm" -- "$0" --inner "$bin"
fi

bin=$2
work=$(mktemp -d /tmp/pushgrasp-slurm-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
cd "$work"
export SOURCE_DATE_EPOCH=1765000000
submit=$root/tools/cluster/submit
fail() { echo "FAIL: $*" >&2; exit 1; }
now() { date +%s.%N; }
same() {  # same FILE_A FILE_B what
  cmp -s "$1" "$2" || fail "$3: $2 differs from the one-process $1 ($(cmp "$1" "$2" 2>&1 | head -1))"
  echo "ok: $3 is byte-identical to one process's ($(stat -c %s "$2") bytes)"
}

# the map: one process on every core, then 2 shards on the cluster
t0=$(now)
"$bin/pushgrasp-reach" build --quiet --out one/map.pgmap >/dev/null
t1=$(now)
"$submit" map --shards 2 --time 10 --wait -- --out cluster/map.pgmap
t2=$(now)
same one/map.pgmap cluster/map.pgmap "the sharded map"
"$bin/pushgrasp-reach" info cluster/map.pgmap | grep -q "shard 0/1" || fail "the merged map is not a whole map"

# the SSL push and grasp models: one process, then 3 shards
"$bin/pushgrasp-learn" all --class SSL --trials 10 --quiet --threads 2 --out-dir one/models >/dev/null
"$submit" learn --shards 3 --time 10 --wait -- all --class SSL --trials 10 --out-dir cluster/models
same one/models/SSL.pgmodel cluster/models/SSL.pgmodel "the sharded SSL model"
[ "$(ls cluster/models | grep -v '^slurm-learn-')" = SSL.pgmodel ] || fail "cluster/models holds $(ls cluster/models)"

# an executed benchmark on that map and model: one process, then 2 shards
bench=(--runs 1 --random 1 --mode push --map cluster/map.pgmap --model cluster/models/SSL.pgmodel)
"$bin/pushgrasp-exec" bench "${bench[@]}" --json --out one/bench.json >/dev/null
"$submit" bench --shards 2 --time 10 --wait -- "${bench[@]}" --out cluster/bench.json
# results and provenance byte for byte; "timing" (wall clock, the last key) is measured anew
sed '/"timing"/,$d' one/bench.json > one/bench-results.json
sed '/"timing"/,$d' cluster/bench.json > cluster/bench-results.json
grep -q '"results"' cluster/bench-results.json && grep -q '"timing"' cluster/bench.json || fail "cluster/bench.json has no results or timing"
same one/bench-results.json cluster/bench-results.json "the sharded bench result (without its timing)"

# a shard that fails: the merge job never runs, --wait says so and exits 1
set +e
"$submit" map --shards 2 --time 10 --wait -- --out cluster/bad.pgmap --config /nonexistent.yaml 2>err.txt
rc=$?
set -e
[ "$rc" = 1 ] && grep -q "merge job .* ended CANCELLED (a shard failed)" err.txt ||
  fail "a failing shard: rc $rc, $(cat err.txt)"
[ ! -e cluster/bad.pgmap ] || fail "a failed run wrote its output"
echo "ok: a failing shard cancels the merge (rc 1)"

awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN {
  printf "map build wall time: one process %.1f s, 2 shards on the local Slurm %.1f s (submission to merged file)\n", b - a, c - b }'

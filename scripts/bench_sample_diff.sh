#!/bin/sh
# bench_sample_diff.sh - the differential test of the two sampling
# implementations (bench/ref/sample.c and bench/judge/lookup_range.c against tests/ref_plain.c) at length.
#
#   scripts/bench_sample_diff.sh [N] [SEED]
#
# N: 2D lookups (default 20000000: with the cube lookups, N/4, some 160
# million samples compared, 40-70 s on the 2-core development machine).
# SEED: default a new one per run, printed, so a failure can be rerun
# exactly. BUILD names the build folder (default build, as in the Makefile).
# Prints the test's samples/s and the result; exit status 0 when the two
# implementations agree on every input, 1 when not, 2 for a usage error.
set -eu

root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$root/build}
n=${1:-20000000}
seed=${2:-$(date +%s)}
bin=$build/tests/test_sample_diff

if [ ! -x "$bin" ]; then
	echo "bench_sample_diff: $bin not found; build first (make build, or set BUILD)" >&2
	exit 2
fi

echo "bench_sample_diff: $n lookups, seed $seed, $bin"
start=$(date +%s)
rc=0
"$bin" "$n" "$seed" || rc=$?
elapsed=$(($(date +%s) - start))
if [ "$rc" -eq 0 ]; then
	echo "bench_sample_diff: PASS: sample.c and ref_plain agree ($n lookups, seed $seed, ${elapsed} s)"
else
	echo "bench_sample_diff: FAIL (exit $rc): rerun with: $bin $n $seed"
	[ "$rc" -eq 2 ] && exit 2
	exit 1
fi

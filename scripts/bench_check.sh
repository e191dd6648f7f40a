#!/bin/sh
# bench_check.sh [BUILD] [REPS]: the reference-plus-verification time of
# every default case on gl and vk (the least of REPS runs each, default 7),
# so that a change to the reference or the verifier shows what it costs.
set -eu
build=${1:-build}
reps=${2:-7}
for be in gl vk; do
	"$build/tests/bench_check" "$be" "$reps" | tail -n 1
done

#!/bin/sh
# run.sh - runs libFuzzer targets for a while each and prints their figures.
#
#   sh fuzz/run.sh FUZZ_BUILD SECONDS TARGET...     (make fuzz runs it)
#
# Each target runs for SECONDS under `nice -n ${FUZZ_NICE:-19}` on
# FUZZ_BUILD/corpus/TARGET (kept between runs: new inputs go there), with
# FUZZ_BUILD/seeds/TARGET (fuzz/mkseeds.sh) and fuzz/regressions/TARGET
# read as seeds. Crashes, leaks, timeouts and out-of-memory inputs are
# left in FUZZ_BUILD/crashes/TARGET/ (reproduce: FUZZ_BUILD/fuzz/fuzz_TARGET
# FILE; then fix it and keep FILE in fuzz/regressions/TARGET/). The log of
# each run is FUZZ_BUILD/logs/TARGET.log.
#
# Limits: texbench refuses an image over 16384 texels a side before it
# allocates (bench/io/image.h), 1 GiB of RGBA8 at most, which must pass
# the fuzzer's limits so that texbench's own check, not libFuzzer's, is
# what stops a larger declared size: -malloc_limit_mb 2048 (one
# allocation), -rss_limit_mb 3072; -timeout 60 s for one input (a
# 16384-square image decodes in seconds under the sanitizers).
# Exit status: 1 when any target left a crash input, else 0.
set -eu

FB=$1
SECONDS_EACH=$2
shift 2
HERE=$(cd "$(dirname "$0")" && pwd)
: "${FUZZ_NICE:=19}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:allocator_may_return_null=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

mkdir -p "$FB/logs"
status=0
rows=""
for t in "$@"; do
	mkdir -p "$FB/corpus/$t" "$FB/crashes/$t" "$FB/seeds/$t"
	log="$FB/logs/$t.log"
	before=$(ls "$FB/crashes/$t" | wc -l)
	# -close_fd_mask=3: texbench's own messages (thousands a second) are
	# dropped; libFuzzer's and the sanitizers' reports still come through.
	LSAN_OPTIONS="suppressions=$HERE/lsan.supp:print_suppressions=0" \
		nice -n "$FUZZ_NICE" "$FB/fuzz/fuzz_$t" -max_total_time="$SECONDS_EACH" -print_final_stats=1 \
		-rss_limit_mb=3072 -malloc_limit_mb=2048 -timeout=60 -close_fd_mask=3 \
		-artifact_prefix="$FB/crashes/$t/" "$FB/corpus/$t" "$FB/seeds/$t" "$HERE/regressions/$t" \
		> "$log" 2>&1 || true
	execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
	rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
	last=$(grep -aE '^#[0-9]+.*cov: ' "$log" | tail -1 || true)
	cov=$(echo "$last" | sed -n 's/.* cov: \([0-9]*\).*/\1/p')
	ft=$(echo "$last" | sed -n 's/.* ft: \([0-9]*\).*/\1/p')
	corp=$(echo "$last" | sed -n 's/.* corp: \([0-9]*\)\/.*/\1/p')
	files=$(ls "$FB/corpus/$t" | wc -l)
	crashes=$(($(ls "$FB/crashes/$t" | wc -l) - before))
	if [ "$crashes" -gt 0 ]; then
		status=1
	fi
	row=$(printf '%-11s %12s %8s %6s %7s %7s %7s %8s' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" \
		"${corp:-?}" "$files" "$crashes")
	rows="$rows$row
"
	echo "$row   ($log)"
done
# corpus: libFuzzer's own count at the end; files: the corpus folder's,
# every input it ever kept (earlier runs' too)
printf '\n%-11s %12s %8s %6s %7s %7s %7s %8s\n' target executions exec/s cov ft corpus files crashes
printf '%s' "$rows"
if [ "$status" -ne 0 ]; then
	echo "crash inputs are in $FB/crashes/ (reproduce with $FB/fuzz/fuzz_TARGET FILE)"
fi
exit $status

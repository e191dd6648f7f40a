#!/bin/sh
# runner_faults.sh TEXBENCH SHIM OUTDIR - the runner's failure paths must
# not read as green (issue 21), each planted:
# - a fork() that fails (SHIM, tests/fault_shim.c, as LD_PRELOAD): that
#   case INTERNAL_ERROR with errno's text, the next cases run, exit 1;
# - a device that cannot be opened again after a case crashed (the null
#   backend's TB_NULL_BROKEN_IF, created by the crashing case): the cases
#   left INTERNAL_ERROR naming the case that crashed, exit 1; the same
#   device unable to start at all stays NOT_SUPPORTED, exit 0;
# - out of memory reading a child's line (SHIM): INTERNAL_ERROR that says
#   so, never CRASH;
# - SIGTERM at a random moment, 12 times: the run ends within 3 s (a
#   signal lost before the wait would let the 6 s run finish, or wait out
#   --timeout 30), exit 143,
#   results.json, when written, "interrupted": true.
# Under the sanitizers (TB_SANITIZE=1) the shim's parts are skipped: ASan
# must come first among the libraries and intercepts fork and realloc.
set -u
tb=$1
shim=$2
out=$3
rm -rf "$out"
mkdir -p "$out"
args="run --backend null --frames 3 --warmup 1 --trials 1 --quiet --no-quality"
pass3="selftest:behaviour=pass selftest:behaviour=slow:ms=2 selftest:behaviour=slow:ms=3"
run() { # NAME ARGS...: a run into OUT/NAME, its exit status in OUT/NAME.rc
	name=$1
	shift
	"$@" --out "$out/$name" >"$out/$name.log" 2>&1
	echo $? >"$out/$name.rc"
}
if [ "${TB_SANITIZE:-0}" != 1 ]; then
	# shellcheck disable=SC2086
	run fork env LD_PRELOAD="$shim" TB_FAULT_FORK_IN=tb__run_backend "$tb" $args $pass3
	# shellcheck disable=SC2086
	run oom env LD_PRELOAD="$shim" TB_FAULT_REALLOC_IN=tb__child_line "$tb" $args $pass3
	# the shim loaded and set to nothing: the same run is green
	# shellcheck disable=SC2086
	run shim_clean env LD_PRELOAD="$shim" "$tb" $args $pass3
fi
# shellcheck disable=SC2086
run reopen env TB_TEST_CRASH_MARKER="$out/broken" TB_NULL_BROKEN_IF="$out/broken" "$tb" $args \
	selftest:behaviour=pass selftest:behaviour=crash selftest:behaviour=slow:ms=2 selftest:behaviour=slow:ms=3
# the clean twin: a crash that leaves the device working
# shellcheck disable=SC2086
run crash_ok env TB_TEST_CRASH_MARKER="$out/marker2" "$tb" $args selftest:behaviour=pass selftest:behaviour=crash \
	selftest:behaviour=slow:ms=2
touch "$out/never.flag"
# shellcheck disable=SC2086
run never env TB_NULL_BROKEN_IF="$out/never.flag" "$tb" $args selftest:behaviour=pass
# signals at random moments: 12 runs of three cases of 2 s each (6 s unless stopped), each
# stopped after 0.1 to 1.4 s (before the run starts, or during a case)
i=0
: >"$out/signals"
while [ $i -lt 12 ]; do
	delay=$(awk -v s="$i$$" 'BEGIN { srand(s); printf "%.3f", 0.1 + rand() * 1.3 }')
	# shellcheck disable=SC2086
	"$tb" run --backend null --frames 40 --warmup 1 --trials 1 --quiet --timeout 30 --out "$out/sig$i" \
		selftest:behaviour=slow:ms=50 selftest:behaviour=slow:ms=51 selftest:behaviour=slow:ms=52 \
		>"$out/sig$i.log" 2>&1 &
	pid=$!
	sleep "$delay"
	t0=$(date +%s.%N)
	kill -TERM "$pid" 2>/dev/null
	wait "$pid"
	rc=$?
	t1=$(date +%s.%N)
	echo "$i $delay $rc $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')" >>"$out/signals"
	i=$((i + 1))
done
python3 - "$out" "${TB_SANITIZE:-0}" "$(dirname "$0")" <<'PY'
import json, os, sys
out, sanitize = sys.argv[1], sys.argv[2] == "1"
sys.path.insert(0, sys.argv[3])
from results import Checks, load
t = Checks()
rc = lambda name: int(open("%s/%s.rc" % (out, name)).read())
cases = lambda name: {c["case"]: c for c in load(out, name)["cases"]}
if not sanitize:
    f = cases("fork")
    first = f.get("selftest.pass", {})
    t.check(first.get("status") == "INTERNAL_ERROR" and "fork() failed" in first.get("reason", "")
            and "Resource temporarily unavailable" in first.get("reason", ""),
            "a failed fork: that case INTERNAL_ERROR with errno's text (%s: %s)"
            % (first.get("status"), first.get("reason")))
    t.check(sorted(c["status"] for n, c in f.items() if n != "selftest.pass") == ["PASS", "PASS"],
            "after a failed fork the next cases run and pass: %s" % sorted(c["status"] for c in f.values()))
    t.check(rc("fork") == 1, "a failed fork fails the run (exit %d)" % rc("fork"))
    o = cases("oom")
    t.check(len(o) == 3 and all(c["status"] == "INTERNAL_ERROR" and "out of memory" in c["reason"]
                                and "did not crash" in c["reason"] for c in o.values()),
            "out of memory reading the child's line: INTERNAL_ERROR that says so: %s"
            % [(c["status"], c["reason"][:60]) for c in o.values()])
    t.check(rc("oom") == 1, "out of memory fails the run (exit %d)" % rc("oom"))
    t.check(rc("shim_clean") == 0 and all(c["status"] == "PASS" for c in cases("shim_clean").values()),
            "the shim with nothing planted: the run is green (exit %d)" % rc("shim_clean"))
else:
    print("skip (sanitizers): the fork and out-of-memory plants")
r = cases("reopen")
t.check(r["selftest.pass"]["status"] == "PASS" and r["selftest.crash"]["status"] == "CRASH",
        "before the broken device: PASS, then the crash is CRASH")
left = [c for n, c in r.items() if n.startswith("selftest.slow")]
t.check(len(left) == 2 and all(c["status"] == "INTERNAL_ERROR" and
        "could not be opened again after selftest.crash crashed" in c["reason"] for c in left),
        "a device that cannot reopen after a crash: the cases left INTERNAL_ERROR naming it: %s"
        % [(c["status"], c["reason"][:90]) for c in left])
t.check(rc("reopen") == 1, "a device that cannot reopen fails the run (exit %d)" % rc("reopen"))
k = cases("crash_ok")
t.check(k["selftest.slow.ms2"]["status"] == "PASS" if "selftest.slow.ms2" in k else False,
        "the clean twin: after a crash that leaves the device working, the next case passes: %s"
        % {n: c["status"] for n, c in k.items()})
n = cases("never")
t.check(all(c["status"] == "NOT_SUPPORTED" for c in n.values()) and rc("never") == 0,
        "a device that never opens: NOT_SUPPORTED, exit %d" % rc("never"))
slow = []
for line in open(out + "/signals"):
    i, delay, code, took = line.split()
    ok = code == "143" and float(took) < 3.0
    path = "%s/sig%s/results.json" % (out, i)
    if os.path.exists(path):
        ok = ok and json.load(open(path)).get("interrupted") is True
    if not ok:
        slow.append((i, delay, code, took))
t.check(not slow, "SIGTERM at 12 random moments: each run ends within 3 s with 143 and an interrupted "
        "results.json (failed: run, delay, exit, seconds %s)" % slow)
t.finish("runner_faults")
PY

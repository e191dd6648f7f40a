#!/bin/sh
# isolation.sh TEXBENCH OUTDIR - a case that hangs or crashes costs only
# itself, on gl and vk (issue 13; tests/harness_null.sh does the same on
# null): a planted hang (selftest: a draw that sleeps for ever; llvmpipe
# and lavapipe cap shader loops at 65535 iterations, so a shader cannot
# hang them) ends as TIMEOUT within the stated --timeout, its child
# killed, and the next case runs and passes; a planted crash (SIGSEGV) is
# CRASH and the next case passes. Exit 77 (skip) when neither backend starts.
set -u
tb=$1
out=$2
rm -rf "$out"
start=$(date +%s)
"$tb" run --backend gl,vk --timeout 3 --frames 2 --warmup 1 --trials 1 --quiet --out "$out" \
	selftest:behaviour=hang selftest:behaviour=pass selftest:behaviour=crash selftest:behaviour=slow:ms=2 \
	>"$out.log" 2>&1
echo "texbench exit status $? after $(($(date +%s) - start)) s"
python3 - "$out" "$(dirname "$0")" "$(($(date +%s) - start))" <<'PY'
import os, sys
out, secs = sys.argv[1], int(sys.argv[3])
sys.path.insert(0, sys.argv[2])
from results import begin
d, started, t = begin(os.path.dirname(out), os.path.basename(out))
want = {"selftest.hang": "TIMEOUT", "selftest.pass": "PASS", "selftest.crash": "CRASH", "selftest.slow.ms2": "PASS"}
for be in ("gl", "vk"):
    got = {c["case"]: c for c in d["cases"] if c["backend"] == be}
    if be not in started:
        t.check(False, "%s started" % be)
        continue
    for name, status in want.items():
        c = got.get(name)
        t.check(c is not None and c["status"] == status, "%s %s: %s (want %s; %s)" %
                (be, name, c and c["status"], status, c and c["reason"]))
    hang = got.get("selftest.hang", {})
    t.check("within 3 s" in hang.get("reason", ""), "%s: the hang was stopped at the stated 3 s (%s)"
            % (be, hang.get("reason")))
    t.check(any("tb_run_case" in f for f in (hang.get("hang") or {}).get("backtrace", [])),
            "%s: the hang's backtrace says where it was (%s)" % (be, hang.get("reason")))
    crash = got.get("selftest.crash", {})
    t.check(any("tb_run_case" in f for f in (crash.get("crash") or {}).get("backtrace", [])),
            "%s: the crash's backtrace (%s)" % (be, crash.get("reason")))
# two hangs of 3 s and the rest: well under 3 s per case more
t.check(secs < 2 * 3 + 30, "the whole run took %d s" % secs)
t.finish("isolation")
PY

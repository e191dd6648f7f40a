#!/bin/sh
# interrupt.sh TEXBENCH OUTDIR - a run stopped by a signal keeps what it
# measured (issue 13): once a case has finished,
# - SIGTERM to texbench: exit status 143, the case under way killed (no
#   child left), results.json written with the finished cases only (as many
#   as results.jsonl holds, fewer than asked) and "interrupted": true;
# - SIGINT to its whole process group, as Ctrl-C sends it (the child dies of
#   it too): exit status 130, the same results;
# - an uninterrupted run says "interrupted": false.
set -u
tb=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
cases="selftest:behaviour=slow:ms=40 selftest:behaviour=slow:ms=41 selftest:behaviour=slow:ms=42
selftest:behaviour=slow:ms=43 selftest:behaviour=slow:ms=44 selftest:behaviour=slow:ms=45"
args="run --backend null --frames 25 --warmup 1 --trials 1 --quiet"
# wait_first DIR: until DIR/results.jsonl holds a finished case (at most 30 s)
wait_first() {
	n=0
	while [ "$n" -lt 300 ] && ! [ -s "$1/results.jsonl" ]; do
		sleep 0.1
		n=$((n + 1))
	done
}
# shellcheck disable=SC2086
"$tb" $args --out "$out/term" $cases >"$out/term.log" 2>&1 &
pid=$!
wait_first "$out/term"
kill -TERM "$pid"
wait "$pid"
echo "term $?" >"$out/status"
# setsid: texbench leads its own process group, which gets the SIGINT
# shellcheck disable=SC2086
setsid "$tb" $args --out "$out/int" $cases >"$out/int.log" 2>&1 &
pid=$!
wait_first "$out/int"
kill -INT "-$pid" # dash: a negative pid is the process group
wait "$pid"
echo "int $?" >>"$out/status"
"$tb" $args --out "$out/whole" selftest:behaviour=pass >"$out/whole.log" 2>&1
echo "whole $?" >>"$out/status"
sleep 0.5 # a child that outlived its parent would still be here
left=$(pgrep -f "texbench $args --out $out/" | wc -l)
python3 - "$out" "$left" "$(dirname "$0")" <<'PY'
import json, sys
out, left = sys.argv[1], int(sys.argv[2])
sys.path.insert(0, sys.argv[3])
from results import Checks, load
t = Checks()
status = dict(line.split() for line in open(out + "/status"))
for name, code, sig in (("term", "143", "SIGTERM"), ("int", "130", "SIGINT")):
    d = load(out, name)
    lines = [json.loads(l) for l in open("%s/%s/results.jsonl" % (out, name))]
    names = [c["case"] for c in d["cases"]]
    t.check(status[name] == code, "%s: exit status %s (want %s)" % (sig, status[name], code))
    t.check(d.get("interrupted") is True, "%s: results.json says interrupted" % sig)
    t.check(1 <= len(names) < 6 and names == [c["case"] for c in lines],
            "%s: the %d finished cases kept, the same as results.jsonl's, fewer than the 6 asked" % (sig, len(names)))
    t.check(all(c["status"] == "PASS" for c in d["cases"]), "%s: no case recorded as a crash" % sig)
    t.check(sig in open("%s/%s.log" % (out, name)).read(), "%s: the run says what stopped it" % sig)
w = load(out, "whole")
t.check(status["whole"] == "0" and w.get("interrupted") is False, "an uninterrupted run: interrupted false")
t.check(left == 0, "no texbench process left behind (%d)" % left)
t.finish("interrupt")
PY

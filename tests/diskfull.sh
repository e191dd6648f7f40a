#!/bin/sh
# diskfull.sh TEXBENCH OUTDIR - a write that fails mid-run (issue 13): under
# `ulimit -f` (files of at most 4 KB, about two cases of results.jsonl),
# texbench is not killed (SIGXFSZ), says which file it cannot write,
# keeps results.jsonl ending with the last case written whole (every line
# parses), runs every case anyway (the summary lists them), reports that
# results.json could not be written either, and exits 1.
set -u
tb=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
cases=""
for ms in 1 2 3 4 5 6 7 8; do
	cases="$cases selftest:behaviour=slow:ms=$ms"
done
# 8 blocks of 512 bytes (dash's unit for ulimit -f)
# shellcheck disable=SC2086
sh -c 'ulimit -f 8; exec "$@"' sh "$tb" run --backend null --frames 5 --warmup 1 --trials 1 \
	--out "$out/run" $cases >"$out/stdout" 2>"$out/stderr"
echo $? >"$out/status"
python3 - "$out" "$(dirname "$0")" <<'PY'
import json, sys
out = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from results import Checks
t = Checks()
status = open(out + "/status").read().strip()
err = open(out + "/stderr").read()
stdout = open(out + "/stdout").read()
t.check(status == "1", "exit status 1, not killed by SIGXFSZ (%s)" % status)
t.check("cannot write '%s/run/results.jsonl'" % out in err and "File too large" in err,
        "the error names results.jsonl and why (%s)" % err.strip()[:200])
lines = open(out + "/run/results.jsonl").read().splitlines()
ok = True
for l in lines:
    try:
        json.loads(l)
    except ValueError:
        ok = False
t.check(1 <= len(lines) < 8 and ok, "results.jsonl keeps %d whole cases, every line parses" % len(lines))
rows = [l for l in stdout.splitlines() if l.startswith("selftest.slow")]
t.check(len(rows) == 8 and all(" PASS " in r for r in rows), "every case still ran (the summary lists %d of 8)"
        % len(rows))
t.check("results.json" in err.replace("results.jsonl", ""), "results.json's failed write is said too")
t.finish("diskfull")
PY

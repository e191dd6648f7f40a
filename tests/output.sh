#!/bin/sh
# output.sh TEXBENCH OUTDIR - what a run prints for a person and a CI log
# (issue 21): with stdout not a terminal, a line as each case finishes,
# before the end; the end's verdict line per backend with its device, first;
# a table whose columns fit a 74-character case name and gl:compat; a footer
# that explains every column of the table's header.
set -u
tb=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
long="filters:min=linear_mipmap_linear:bias=-1.5:bias_stage=shader"
"$tb" run --backend 'null=selftest.*,gl:compat' --frames 3 --warmup 1 --trials 1 --no-quality --out "$out/run" \
	selftest:behaviour=pass selftest:behaviour=fail "$long" >"$out/stdout" 2>"$out/stderr"
echo $? >"$out/rc"
python3 - "$out" "$(dirname "$0")" <<'PY'
import re, sys
out = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from results import Checks, load
t = Checks()
lines = open(out + "/stdout").read().split("\n")
d = load(out, "run")
names = [(c["backend"], c["case"], c["status"]) for c in d["cases"]]
prog = [l for l in lines if re.match(r"^\[\d+/\d+\] ", l)]
t.check(len(prog) == len(names) == 5, "a line per finished case: %d lines for %d cases" % (len(prog), len(names)))
t.check(all(l.startswith("[%d/%d] %s %s: %s" % (i + 1, len(names), b, n, s))
            for i, (l, (b, n, s)) in enumerate(zip(prog, names))),
        "each line: [k/N] backend case: STATUS, in the order they finished: %s" % prog[:2])
first_verdict = next((i for i, l in enumerate(lines) if re.match(r"^(null|gl:compat) \(", l)), -1)
header = next((i for i, l in enumerate(lines) if l.startswith("case ")), -1)
t.check(0 <= first_verdict < header and max(lines.index(l) for l in prog) < first_verdict,
        "the verdict lines come after the case lines and before the table")
verdicts = lines[first_verdict:first_verdict + 2]
t.check(re.match(r"^null \(texbench null backend\): NOT conformant: .*FAIL \d+", verdicts[0]) is not None,
        "null's verdict names its device and says not conformant: %s" % verdicts[0])
t.check(re.match(r"^gl:compat \(llvmpipe\): NOT conformant: FAIL 1, (QUALITY_WARNING 1, )?PASS \d+$", verdicts[1])
        is not None,
        "gl:compat's verdict names llvmpipe: %s" % verdicts[1])
head = lines[header]
rows = [l for l in lines[header + 1:] if l.split(" ")[0] in set(n for _, n, _ in names)]
cols = [m.start() for m in re.finditer(r"\S+", head)]
names_in_head = head.split()
ok = bool(rows)
for r in rows:
    starts = [m.start() for m in re.finditer(r"\S+", r)]
    # case, backend and status start where their headings do
    ok = ok and starts[:3] == cols[:3] and len(r) == len(head)
t.check(ok and len(rows) == len(names), "every row's columns start under their headings and end with the header "
        "(a 74-character name and gl:compat): %d rows" % len(rows))
foot = "\n".join(lines[header:])
t.check(all(re.search(r"^%s: " % n, foot, re.M) for n in names_in_head if n not in ("case", "backend", "status")),
        "the footer explains every column: %s" % [n for n in names_in_head if not re.search(r"^%s: " % n, foot, re.M)])
t.finish("output")
PY

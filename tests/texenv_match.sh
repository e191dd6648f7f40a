#!/bin/sh
# texenv_match.sh TEXBENCH OUTDIR - the texture environment's two variants
# on gl:compat: for every mode and format the shader variant (GLSL) and the
# fixed-function variant (glTexEnv) both pass the reference (PASS or
# QUALITY_WARNING), and the fixed variant's own comparison found the two
# rendered images within 2/255 of each other (metric shader_fixed_max_diff).
# Exit 77 (skip) when gl:compat cannot start; a gl:compat without fixed
# function (its cases NOT_SUPPORTED) fails.
set -u
tb=$1
out=$2
rm -rf "$out"
"$tb" run --backend gl:compat --frames 2 --warmup 0 --out "$out" --quiet texenv
echo "texbench exit status $?"
python3 - "$out/results.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
be = d["backends"][0]
if not be["started"]:
    print("skip: gl:compat did not start: %s" % be.get("reason"))
    sys.exit(77)
got = {c["case"]: c for c in d["cases"]}
bad = []
for mode in ("replace", "modulate", "decal", "blend"):
    for fmt in ("rgb", "rgba"):
        for variant in ("shader", "fixed"):
            name = "texenv.%s.%s.%s" % (mode, fmt, variant)
            c = got.get(name)
            if c is None:
                bad.append("%s: not run" % name)
                continue
            if c["status"] not in ("PASS", "QUALITY_WARNING"):
                bad.append("%s: %s %s" % (name, c["status"], c["reason"]))
            diff = (c.get("metrics") or {}).get("shader_fixed_max_diff")
            if variant == "fixed" and (diff is None or diff > 2):
                bad.append("%s: shader and fixed function differ by %s/255" % (name, diff))
            print("%-28s %-15s%s" % (name, c["status"], "" if diff is None else " max diff %d/255" % diff))
for b in bad:
    print("FAIL", b)
print("%d cases, %d problems" % (len(got), len(bad)))
sys.exit(1 if bad else 0)
PY

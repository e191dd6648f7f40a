#!/bin/sh
# lit_torus.sh TEXBENCH OUTDIR - the hidden lit_torus technique (issue 7): a
# lit, normal-mapped torus reflecting a cube whose face +X is rendered in a
# first pass, judged with its interval twin. On gl and vk the correct
# shaders pass (PASS or QUALITY_WARNING, the cube face too) and each defect
# planted in the GLSL only (a wrong sign in reflect, a missing normalize)
# FAILs. Exit 77 (skip) when neither backend starts; one that does not
# start while the other does fails.
set -u
tb=$1
out=$2
rm -rf "$out"
"$tb" run --backend gl,vk --frames 2 --warmup 1 --out "$out" --quiet \
	lit_torus:defect=none lit_torus:defect=reflect_sign lit_torus:defect=no_normalize
echo "texbench exit status $?"
python3 - "$out/results.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
started = [b["name"] for b in d["backends"] if b["started"]]
if not started:
    print("skip: neither gl nor vk started")
    sys.exit(77)
want = {"none": ("PASS", "QUALITY_WARNING"), "reflect_sign": ("FAIL",), "no_normalize": ("FAIL",)}
got = {(c["backend"], c["case"]): c for c in d["cases"]}
bad = []
for be in ("gl", "vk"):
    for defect, ok in want.items():
        name = "lit_torus." + defect
        c = got.get((be, name))
        why = None
        if c is None:
            why = "not run"
        elif c["status"] not in ok:
            why = "%s, want %s (%s)" % (c["status"], " or ".join(ok), c["reason"])
        elif defect == "none":
            faces = [i for i in c.get("metrics", {}).get("images", []) if i["name"] == "face_px"]
            if not faces or faces[0]["status"] not in ok:
                why = "the cube face is %s" % (faces[0]["status"] if faces else "missing")
        if why:
            bad.append(name)
            print("FAIL %s %s: %s" % (be, name, why))
        else:
            print("ok   %s %s: %s" % (be, name, c["status"]))
print("%d failed" % len(bad))
sys.exit(1 if bad else 0)
PY

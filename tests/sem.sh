#!/bin/sh
# sem.sh TEXBENCH OUTDIR - sphere environment mapping (issue 9) on gl, vk
# and gl:compat: the default cases PASS or warn and carry quality figures
# against the ray-traced ideal (fixed-function GL_SPHERE_MAP on gl:compat,
# NOT_SUPPORTED elsewhere); seen from the side, away from the view the sphere map
# is made for, SEM's FLIP against the ideal is at least twice the front
# view's (its view dependence, measured); the document's m without its
# factor 2 (planted in the GLSL only) FAILs, per pixel and per vertex.
# Exit 77 (skip) when neither backend starts.
set -u
tb=$1
out=$2
rm -rf "$out"
"$tb" run --backend gl,vk,gl:compat --frames 2 --warmup 1 --trials 1 --quiet --out "$out/defaults" sem
echo "texbench defaults: exit status $?"
"$tb" run --backend gl,vk --frames 2 --warmup 1 --trials 1 --quiet --out "$out/planted" \
	sem:defect=no_factor_2 sem:defect=no_factor_2:coords=per_vertex
echo "texbench planted: exit status $?"
python3 - "$out" "$(dirname "$0")" <<'PY'
import sys
sys.path.insert(0, sys.argv[2])
from results import begin, load
out = sys.argv[1]
d, started, t = begin(out)
check = t.check
check(sorted(started) == ["gl", "gl:compat", "vk"], "gl, vk and gl:compat start (%s)" % started)
flip = {}
for c in d["cases"]:
    q = c.get("quality") or {}
    if c["params"]["variant"] == "fixed" and c["backend"] != "gl:compat":
        check(c["status"] == "NOT_SUPPORTED" and "gl:compat" in c["reason"],
              "%s %s: NOT_SUPPORTED outside gl:compat" % (c["backend"], c["case"]))
        continue
    flip[(c["backend"], c["case"])] = q.get("flip_mean")
    check(c["status"] in ("PASS", "QUALITY_WARNING") and q.get("flip_mean") is not None
          and q.get("ideal", "").startswith("ray-traced"),
          "%s %s: %s, FLIP %s %s" % (c["backend"], c["case"], c["status"], q.get("flip_mean"), c["reason"]))
for be in ("gl", "vk"):
    front = flip.get((be, "sem.sphere.per_pixel.size256.linear"))
    side = flip.get((be, "sem.sphere.view_side.per_pixel.size256.linear"))
    check(front is not None and side is not None and side >= 2 * front,
          "%s: the side view is further from the ideal (FLIP %s) than the front (%s)" % (be, side, front))
p = load(out, "planted")
check(len(p["cases"]) == 4, "planted: 4 results")
for c in p["cases"]:
    check(c["status"] == "FAIL", "planted %s %s: %s (%s)" % (c["backend"], c["case"], c["status"], c["reason"]))
t.finish("sem")
PY

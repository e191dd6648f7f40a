#!/bin/sh
# cem_static.sh TEXBENCH OUTDIR ASSETS - static cube environment mapping
# (issue 9) on gl and vk:
# - the default cases PASS or warn (seamless=off is NOT_SUPPORTED on vk,
#   which has no switch) and carry quality figures against the ray-traced
#   ideal;
# - the planted device-side faults FAIL: +X and -X swapped, +Y upside
#   down, R left in eye space, seamless filtering off while it was asked
#   for (gl; vk cannot switch it off: NOT_SUPPORTED);
# - a user's set of six faces (--cube-faces PATTERN) runs; every bad set
#   (a missing face, a face not square, faces of different sizes, a size
#   not a power of two under pot=require, a pattern without {face}) is
#   refused before any case runs: exit 2, the message naming the file and
#   what was expected (tests/bad_inputs.sh has every kind);
# - variant=fixed on gl:compat (GL_REFLECTION_MAP, the texture matrix taking
#   R to world space) passes, and FAILs with the texture matrix left out.
# Exit 77 (skip) when neither backend starts.
set -u
tb=$1
out=$2
assets=$3
rm -rf "$out"
run() { # run NAME ARGS...: one run into $out/NAME
	name=$1
	shift
	"$tb" run --backend gl,vk --frames 2 --warmup 1 --trials 1 --quiet --out "$out/$name" "$@" >"$out.$name.log" 2>&1
	echo "texbench $name: exit status $?"
}
refused() { # refused NAME ARGS...: a run that must stop before its first case: its message and status kept
	name=$1
	shift
	"$tb" run --backend gl,vk --frames 2 --warmup 1 --trials 1 --quiet --out "$out/$name" "$@" >"$out.$name.log" 2>&1
	echo $? >"$out.$name.rc"
}
mkdir -p "$out"
run defaults cem_static
run planted cem_static:defect=swap_faces cem_static:defect=flip_face cem_static:defect=eye_space_r \
	cem_static:defect=no_seamless:size=16:filter=linear
run user --cube-faces "$assets/cube/good_{face}.png" cem_static:object=sphere cem_static:object=torus:filter=trilinear
refused missing --cube-faces "$assets/cube/missing_{face}.png" cem_static:object=sphere
refused nonsquare --cube-faces "$assets/cube/nonsquare_{face}.png" cem_static:object=sphere
refused mixed --cube-faces "$assets/cube/mixed_{face}.png" cem_static:object=sphere
refused npot --cube-faces "$assets/cube/npot_{face}.png" cem_static:object=sphere:pot=require
refused nopattern --cube-faces "$assets/cube/good.png" cem_static:object=sphere
"$tb" run --backend gl:compat --frames 2 --warmup 1 --trials 1 --quiet --out "$out/fixed" \
	cem_static:object=sphere:mix=1:variant=fixed cem_static:object=torus:view=side:filter=trilinear:mix=1:variant=fixed \
	cem_static:object=torus:view=side:mix=1:variant=fixed:defect=eye_space_r >"$out.fixed.log" 2>&1
echo "texbench fixed: exit status $?"
python3 - "$out" "$(dirname "$0")" "$assets" <<'PY'
import sys
sys.path.insert(0, sys.argv[2])
from results import begin, load as load_run
out = sys.argv[1]
assets = sys.argv[3]
def load(name):
    return load_run(out, name)
d, started, t = begin(out)
check = t.check
check(sorted(started) == ["gl", "vk"], "gl and vk start (%s)" % started)
for c in d["cases"]:
    name = "%s %s" % (c["backend"], c["case"])
    if c["params"]["variant"] == "fixed":
        check(c["status"] == "NOT_SUPPORTED" and "fixed-function" in c["reason"],
              name + ": NOT_SUPPORTED without the fixed-function stage")
        continue
    if "seamless_off" in c["case"] and c["backend"] == "vk":
        check(c["status"] == "NOT_SUPPORTED" and "seamless" in c["reason"], name + ": NOT_SUPPORTED on vk")
        continue
    q = c.get("quality") or {}
    check(c["status"] in ("PASS", "QUALITY_WARNING"), "%s: %s %s" % (name, c["status"], c["reason"]))
    check(q.get("flip_mean") is not None and q.get("ideal", "").startswith("ray-traced"),
          "%s: quality against the ray-traced ideal (FLIP %s)" % (name, q.get("flip_mean")))
for c in load("planted")["cases"]:
    if "no_seamless" in c["case"] and c["backend"] == "vk":
        check(c["status"] == "NOT_SUPPORTED" and "cannot be planted" in c["reason"],
              "planted vk %s: NOT_SUPPORTED (%s)" % (c["case"], c["reason"]))
        continue
    check(c["status"] == "FAIL", "planted %s %s: %s (%s)" % (c["backend"], c["case"], c["status"], c["reason"]))
u = load("user")
for c in u["cases"]:
    check(c["status"] in ("PASS", "QUALITY_WARNING") and c["metrics"]["user_faces"] and c["metrics"]["face_size"] == 32
          and len(c["metrics"]["faces"]) == 6,
          "user faces %s %s: %s %s" % (c["backend"], c["case"], c["status"], c["reason"]))
want = {
    "missing": "missing_negx.png",
    "nonsquare": "nonsquare_posy.png",
    "mixed": "mixed_negz.png",
    "npot": "npot_posx.png",
    "nopattern": "has no {face}",
}
what = {"nonsquare": "expected square", "mixed": "faces differ in size", "npot": "pot=require",
        "missing": "not found", "nopattern": "--cube-faces"}
import os
for name, needle in want.items():
    rc = int(open("%s.%s.rc" % (out, name)).read())
    said = open("%s.%s.log" % (out, name)).read()
    check(rc == 2 and not os.path.exists("%s/%s" % (out, name))
          and any(needle in l and what[name] in l for l in said.splitlines()),
          "bad set %s: exit %d (want 2) before any case, naming %s (%s)" % (name, rc, needle, said[:300]))
fx = load("fixed")
if [b for b in fx["backends"] if b["started"]]:
    for c in fx["cases"]:
        want_fail = "defect" in c["case"]
        check(c["status"] == "FAIL" if want_fail else c["status"] in ("PASS", "QUALITY_WARNING"),
              "fixed-function (GL_REFLECTION_MAP and the texture matrix) %s: %s %s" % (c["case"], c["status"], c["reason"]))
else:
    print("note: gl:compat did not start; the fixed-function variant is not checked")
t.finish("cem_static")
PY

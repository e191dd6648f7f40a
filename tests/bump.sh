#!/bin/sh
# bump.sh TEXBENCH OUTDIR ASSETS - bump mapping (issue 10) on gl and vk:
# - the default cases PASS or warn, each with its quality against the
#   ray-cast true surface and its frame time; at the grazing view parallax
#   occlusion is nearer the true surface (FLIP) than parallax mapping;
# - world space gives the tangent-space image within the rules: the GPU
#   draws world space (--define SPACE_WORLD) against the tangent-space
#   reference and passes; the define takes effect (with it, the planted
#   world-space light vector, a tangent-space fault, no longer FAILs);
# - each planted defect (GLSL only) FAILs;
# - the shipped maps (assets/bump, made at build time from the same height
#   field) as user maps give the built-in images: the shipped normal and
#   base maps the same verdicts and quality figures (the ideal is the
#   built-in field's either way); the shipped height map the same verdicts,
#   its ideal the map's own surface (bilinear), near the field's; the maps
#   recorded as the user's; the green-down map with normal_y=down passes;
# - coloured ambient, diffuse and specular terms (the *_tint options) pass;
# - a bad, a missing and (pot=require) a non-power-of-two map are refused
#   before any case runs (exit 2, the message naming the option and the
#   file; tests/bad_inputs.sh has every kind).
# Exit 77 (skip) when neither backend starts.
set -u
tb=$1
out=$2
assets=$3
rm -rf "$out"
run() { # OUT ARGS...: a short run; prints its exit status
	o=$1
	shift
	"$tb" run --backend gl,vk --frames 2 --warmup 1 --trials 1 --quiet --out "$out/$o" "$@"
	echo "texbench $o: exit status $?"
}
refused() { # OUT ARGS...: a run that must stop before its first case: its message and exit status kept
	o=$1
	shift
	"$tb" run --backend gl,vk --frames 2 --warmup 1 --trials 1 --quiet --out "$out/$o" "$@" >"$out/$o.log" 2>&1
	echo $? >"$out/$o.rc"
}
run defaults bump
# (--no-quality where only verdicts are read: the figures are for the defaults and the shipped maps)
run world --no-quality --size 128x128 --define SPACE_WORLD bump:mesh=torus:relief=normal_map bump:mesh=plane:relief=normal_map \
	bump:mesh=torus:relief=height_map bump:mesh=plane:relief=parallax_occlusion:camera=grazing \
	bump:mesh=torus:relief=normal_map:defect=world_light
run planted --no-quality --size 128x128 bump:mesh=torus:relief=normal_map:defect=green_flip \
	bump:mesh=plane:relief=normal_map:defect=handedness bump:mesh=torus:relief=normal_map:defect=world_light \
	bump:mesh=torus:relief=normal_map:defect=reflect_sign bump:mesh=plane:relief=normal_map:defect=no_renormalize \
	bump:mesh=torus:relief=height_map:defect=deriv_scale \
	bump:mesh=plane:relief=parallax:camera=grazing:defect=green_flip \
	bump:mesh=plane:relief=parallax:camera=grazing:defect=parallax_sign \
	bump:mesh=plane:relief=parallax_occlusion:camera=grazing:defect=green_flip \
	bump:mesh=plane:relief=parallax_occlusion:camera=grazing:defect=parallax_sign
run shipped_builtin --size 128x128 bump:mesh=torus:relief=normal_map bump:mesh=torus:relief=height_map \
	bump:mesh=plane:relief=parallax:camera=grazing
run shipped_user --size 128x128 --normal-map "$assets/bump/normal.png" --base-map "$assets/bump/base.png" \
	bump:mesh=torus:relief=normal_map bump:mesh=plane:relief=parallax:camera=grazing
run shipped_height --size 128x128 --height-map "$assets/bump/height.png" bump:mesh=torus:relief=height_map \
	bump:mesh=plane:relief=parallax:camera=grazing
run tinted --no-quality --size 128x128 bump:mesh=torus:relief=normal_map:ambient_tint=cool:diffuse_tint=warm:specular_tint=blue \
	bump:mesh=torus:relief=none_per_vertex:diffuse_tint=red
run green_down --no-quality --size 128x128 --normal-map "$assets/bump/normal_down.png" bump:mesh=torus:relief=normal_map:normal_y=down
mkdir -p "$out"
refused bad_normal --size 64x64 --normal-map "$assets/bad/truncated.tga" bump:relief=normal_map bump:relief=height_map
refused missing_height --size 64x64 --height-map "$assets/bump/no_such_map.png" bump:relief=height_map
refused npot_base --size 64x64 --base-map "$assets/images/npot_100x60.tga" bump:relief=normal_map:pot=require
python3 - "$out" "$(dirname "$0")" <<'PY'
import sys
out = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from results import begin, load as load_run
def load(name):
    return load_run(out, name)
d, started, t = begin(out)
check = t.check
ok_status = ("PASS", "QUALITY_WARNING")
check(sorted(started) == ["gl", "vk"], "gl and vk start (%s)" % started)
check(len(d["cases"]) == 14, "defaults: 7 cases on 2 backends (%d results)" % len(d["cases"]))
flip = {}
for c in d["cases"]:
    q = c.get("quality") or {}
    ms = (c.get("frame_ms") or {}).get("median")
    flip[(c["backend"], c["case"])] = q.get("flip_mean")
    check(c["status"] in ok_status and q.get("ideal", "").startswith("ray-cast true surface")
          and None not in (q.get("psnr_db"), q.get("ssim"), q.get("flip_mean")) and ms,
          "%s %s: %s, PSNR %s SSIM %s FLIP %s, %s ms %s" % (c["backend"], c["case"], c["status"], q.get("psnr_db"),
                                                       q.get("ssim"), q.get("flip_mean"), ms, c["reason"]))
for be in ("gl", "vk"):
    pom = flip.get((be, "bump.plane.parallax_occlusion.cam_grazing"))
    par = flip.get((be, "bump.plane.parallax.cam_grazing"))
    check(pom is not None and par is not None and pom < par,
          "%s grazing: parallax occlusion (FLIP %s) nearer the true surface than parallax (%s)" % (be, pom, par))
for c in load("world")["cases"]:
    control = c["params"]["defect"] == "world_light"
    check(c["status"] in ok_status,
          "%s %s drawn in world space against the tangent-space reference: %s %s%s" %
          (c["backend"], c["case"], c["status"], c["reason"], " (the define took effect)" if control else ""))
p = load("planted")["cases"]
check(len(p) == 20, "planted: 10 defects on 2 backends (%d results)" % len(p))
for c in p:
    check(c["status"] == "FAIL" and c["verify"]["failed_pixels"] > 0,
          "planted %s %s: %s, %d pixels fail" % (c["backend"], c["case"], c["status"], c["verify"]["failed_pixels"]))
builtin = {(c["backend"], c["case"]): c for c in load("shipped_builtin")["cases"]}
check(len(builtin) == 6, "built-in maps: 3 cases on 2 backends")
for run, names, tol, ideal in (("shipped_user", ["base", "normal"], 1e-6, "built-in height field"),
                               ("shipped_height", ["height"], 0.01, "user's height map")):
    user = load(run)["cases"]
    check(len(user) == 4, "%s: 2 cases on 2 backends" % run)
    for c in user:
        b = builtin.get((c["backend"], c["case"]), {})
        maps = c.get("metrics", {}).get("maps", {})
        q, bq = c.get("quality") or {}, b.get("quality") or {}
        check(c["status"] in ok_status and c["status"] == b.get("status")
              and sorted(maps) == names and all(m.get("user") for m in maps.values())
              and q.get("flip_mean") is not None and abs(q.get("flip_mean", 0) - bq.get("flip_mean", 1)) <= tol
              and ideal in q.get("ideal", ""),
              "%s %s %s with the shipped %s: %s (built in: %s), FLIP %s (built in: %s)" %
              (run, c["backend"], c["case"], "+".join(names), c["status"], b.get("status"), q.get("flip_mean"),
               bq.get("flip_mean")))
tinted = load("tinted")["cases"]
check(len(tinted) == 4, "tinted: both cases ran on both backends (%d)" % len(tinted))
for c in tinted:  # the three terms' colours reach the shaders, twins and ideal alike
    check(c["status"] in ok_status, "tinted %s %s: %s %s" % (c["backend"], c["case"], c["status"], c["reason"]))
for c in load("green_down")["cases"]:
    check(c["status"] in ok_status, "%s %s with the green-down map: %s %s" % (c["backend"], c["case"], c["status"],
                                                                             c["reason"]))
import os
for run, option, path in (("bad_normal", "--normal-map", "bad/truncated.tga"),
                          ("missing_height", "--height-map", "bump/no_such_map.png"),
                          ("npot_base", "--base-map", "images/npot_100x60.tga")):
    rc = int(open("%s/%s.rc" % (out, run)).read())
    said = open("%s/%s.log" % (out, run)).read()
    check(rc == 2 and not os.path.exists("%s/%s" % (out, run))
          and any(option in l and path in l for l in said.splitlines()),
          "%s: exit %d (want 2) before any case, naming %s and %s: %s" % (run, rc, option, path, said[:300]))
t.finish("bump")
PY

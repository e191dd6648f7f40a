#!/bin/sh
# cem_dynamic.sh TEXBENCH OUTDIR - dynamic cube environment mapping (issue
# 9) on gl and vk:
# - the default cases PASS or warn, each with its six faces judged as
#   images, quality figures against the ray-traced ideal with the balls,
#   the timed operations "faces" and "final", the face-size sweep 16..1024
#   (cost=on) whose cost grows with the size, the generated chains judged
#   (trilinear), and the faces showing the frames the schedule says
#   (every_frame, one_face_per_frame, every_n);
# - the planted faults FAIL on face +Y alone: the wrong up vector, and a
#   stale face with update=every_frame;
# - whatever the timing drew, an animated case is verified at frame 11 (the
#   sequence 0..11 drawn anew) on every backend, which share its ideal.
# Exit 77 (skip) when neither backend starts.
set -u
tb=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
run() { # run NAME ARGS...: one run into $out/NAME
	name=$1
	shift
	"$tb" run --backend gl,vk --trials 1 --quiet --out "$out/$name" "$@" >"$out/$name.log" 2>&1
	echo "texbench $name: exit status $?"
}
run defaults --frames 9 --warmup 2 cem_dynamic
run planted --frames 2 --warmup 1 cem_dynamic:defect=wrong_up cem_dynamic:defect=stale_face
run animated --time-cap 0.3 cem_dynamic:face=16:object=sphere
python3 - "$out" "$(dirname "$0")" <<'PY'
import sys
sys.path.insert(0, sys.argv[2])
from results import begin, load as load_run
out = sys.argv[1]
def load(name):
    return load_run(out, name)
d, started, t = begin(out)
check = t.check
faces = ["posx", "negx", "posy", "negy", "posz", "negz"]
check(sorted(started) == ["gl", "vk"], "gl and vk start (%s)" % started)
check(len(d["cases"]) == 8, "4 default cases on 2 backends (%d)" % len(d["cases"]))
for c in d["cases"]:
    name = "%s %s" % (c["backend"], c["case"])
    m, p, q = c.get("metrics", {}), c["params"], c.get("quality") or {}
    check(c["status"] in ("PASS", "QUALITY_WARNING"), "%s: %s %s" % (name, c["status"], c["reason"]))
    imgs = {i["name"]: i["status"] for i in m.get("images", [])}
    check(sorted(imgs) == sorted("face_" + f for f in faces) and
          all(s in ("PASS", "QUALITY_WARNING") for s in imgs.values()), "%s: six faces judged (%s)" % (name, imgs))
    check(q.get("flip_mean") is not None and "balls" in q.get("ideal", ""),
          "%s: quality against the ideal with the balls (FLIP %s)" % (name, q.get("flip_mean")))
    ops = c.get("ops") or {}
    check("faces" in ops and "final" in ops, "%s: ops faces and final (%s)" % (name, sorted(ops)))
    if p["cost"] == "on":
        sweep = [ops.get("sweep_face%d" % n, {}).get("ms", {}).get("median") for n in (16, 32, 64, 128, 256, 512, 1024)]
        check(None not in sweep and sweep[-1] > 4 * sweep[2],
              "%s: the face-size sweep 16..1024 (ms %s)" % (name, sweep))
    if p["filter"] == "trilinear":
        chains = m.get("face_mipmaps", {})
        check(sorted(chains) == sorted(faces) and all(len(chains[f]["levels"]) == m["face_levels"] - 1 for f in faces),
              "%s: each face's generated chain judged (%s)" % (name, sorted(chains)))
    frame, shown = m.get("frame"), m.get("face_frames")
    if p["update"] == "every_frame":
        want = [frame] * 6
    elif p["update"] == "one_face_per_frame":
        want = [max([0] + [k for k in range(1, frame + 1) if k % 6 == f]) for f in range(6)]
    else:
        n = int(p["n"])
        want = [frame - frame % n] * 6
    check(shown == want, "%s: faces show frames %s at frame %s (want %s)" % (name, shown, frame, want))
for c in load("planted")["cases"]:
    imgs = {i["name"]: i["status"] for i in c.get("metrics", {}).get("images", [])}
    failing = sorted(k for k, s in imgs.items() if s == "FAIL")
    check(c["status"] == "FAIL" and failing == ["face_posy"],
          "planted %s %s: %s, failing faces %s" % (c["backend"], c["case"], c["status"], failing))
a = {c["backend"]: c for c in load("animated")["cases"]}
if sorted(a) == ["gl", "vk"]:
    for be in ("gl", "vk"):
        c = a[be]
        drawn = c["warmup"]["frames"] + c["frame_ms"]["n"] * c["timing"]["batch"]
        check(c["status"] in ("PASS", "QUALITY_WARNING") and c["metrics"]["frame"] == 11 and drawn > 0,
              "animated %s: %s, verified at frame %s (the sequence 0..11 drawn anew after %d timed frames)"
              % (be, c["status"], c["metrics"]["frame"], drawn))
    check(a["vk"]["quality"]["ideal_cached"], "animated: vk, at the same frame, reuses gl's ideal")
else:
    check(False, "animated: both backends ran (%s)" % sorted(a))
t.finish("cem_dynamic")
PY

#!/bin/sh
# recommend.sh TEXBENCH OUTDIR - `texbench recommend` on results with known
# costs and qualities (written here, not measured): a tiny budget picks the
# cheapest variant, a huge one the best; a FAILing variant, however cheap
# and good, is never picked; costs scale with the pixel count of
# --resolution; only variants of one scene are compared; filters cases with
# marked levels are left out; --min-quality bounds the FLIP; bad input is a
# usage error naming the file.
set -u
tb=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
python3 - "$tb" "$out" "$(dirname "$0")" <<'PY'
import json, subprocess, sys
tb, out = sys.argv[1], sys.argv[2]
sys.path.insert(0, sys.argv[3])
from results import Checks
t = Checks()

def case(tech, name, status, ms, flip, **params):
    return {"case": name, "technique": tech, "backend": "gl", "status": status, "reason": "",
            "params": params, "frame_ms": {"median": ms}, "quality": {"flip_mean": flip, "psnr_db": 30}}

refl = dict(object="sphere", view="front", mix="0.8")
cases = [
    case("sem", "sem.cheap", "PASS", 0.5, 0.30, coords="per_vertex", **refl),
    case("cem_static", "cem.mid", "PASS", 2.0, 0.10, size="128", **refl),
    case("cem_static", "cem.best", "QUALITY_WARNING", 8.0, 0.05, size="1024", **refl),
    case("cem_static", "cem.broken", "FAIL", 0.1, 0.01, size="64", **refl),
    case("cem_static", "cem.torus", "PASS", 0.2, 0.01, size="128", object="torus", view="front", mix="0.8"),
    case("filters", "filters.marked", "PASS", 0.1, 0.01, min="linear", view="floor", levels="marked"),
]
doc = {"schema": "texbench-results/1", "environment": {"size": {"width": 256, "height": 256}},
       "backends": [{"name": "gl", "started": True, "caps": {"renderer": "test device"}}], "cases": cases}
path = out + "/results.json"
json.dump(doc, open(path, "w"))

def rec(*args):
    p = subprocess.run([tb, "recommend", path, "--json"] + list(args), capture_output=True, text=True)
    if p.returncode != 0:
        t.check(False, "recommend %s: exit %d (%s)" % (" ".join(args), p.returncode, p.stderr.strip()))
        return None
    return json.loads(p.stdout)

def family(d, scene="object=sphere view=front mix=0.8"):
    fams = d["devices"][0]["families"]
    f = [f for f in fams if f["family"] == "reflections of the environment" and f["scene"] == scene]
    return f[0] if f else None

d = rec("--budget-ms", "1")
if d:
    f = family(d)
    t.check(f and f["pick"]["case"] == "sem.cheap", "tiny budget (1 ms): the cheapest conformant variant (%s)"
            % (f and f["pick"]))
    t.check(f and f["candidates"] == 3, "the FAIL and the other scene's variant are not candidates (%s)"
            % (f and f["candidates"]))
    t.check(f and f.get("with_larger_budget", {}).get("case") == "cem.best",
            "what 8 ms would buy is named (%s)" % (f and f.get("with_larger_budget")))
    torus = family(d, "object=torus view=front mix=0.8")
    t.check(torus and torus["pick"]["case"] == "cem.torus" and torus["candidates"] == 1,
            "the torus is its own scene (%s)" % (torus and torus["pick"]))
    t.check(d["devices"][0]["not_compared_marked_levels"] == 1, "the marked-levels filters case is left out")
d = rec("--budget-ms", "1000")
if d:
    f = family(d)
    t.check(f and f["pick"]["case"] == "cem.best" and f["runner_up"]["case"] == "cem.mid"
            and "FLIP" in f["runner_up"]["lost"],
            "huge budget: the best quality, the runner-up and why it lost (%s, %s)"
            % (f and f["pick"]["case"], f and f.get("runner_up")))
d = rec("--budget-ms", "5")
if d:
    f = family(d)
    t.check(f and f["pick"]["case"] == "cem.mid", "5 ms at 256x256: cem.mid (%s)" % (f and f["pick"]["case"]))
d = rec("--budget-ms", "5", "--resolution", "512x512")
if d:
    f = family(d)
    t.check(f and f["pick"]["case"] == "sem.cheap" and abs(f["pick"]["cost_ms"] - 2.0) < 1e-9
            and "times 4.000" in d["scaling"],
            "5 ms at 512x512: costs 4x (pixel count), cem.mid no longer fits (%s, %s)"
            % (f and f["pick"], d["scaling"]))
d = rec("--budget-ms", "1000", "--min-quality", "0.2")
if d:
    f = family(d)
    t.check(f and f["pick"]["case"] == "cem.best" and "sem.cheap" not in json.dumps(f),
            "--min-quality 0.2 leaves sem.cheap (FLIP 0.30) out")
d = rec("--budget-ms", "0.01")
if d:
    f = family(d)
    t.check(f and f["pick"] is None and "nothing fits" in f["why"], "nothing fits 0.01 ms: said (%s)"
            % (f and f.get("why")))
p = subprocess.run([tb, "recommend", path, "--budget-ms", "1"], capture_output=True, text=True)
t.check(p.returncode == 0 and "pick      sem.cheap" in p.stdout and "pixel count" in p.stdout,
        "the text output names the pick and the scaling")
for args, needle in (([out + "/missing.json"], "missing.json"), ([tb], "not JSON"),
                     ([path, "--budget-ms", "-1"], "--budget-ms"), ([path, "--resolution", "big"], "--resolution")):
    p = subprocess.run([tb, "recommend"] + args, capture_output=True, text=True)
    t.check(p.returncode == 2 and needle in p.stderr, "recommend %s: exit 2 naming %s (%s)"
            % (" ".join(a.split("/")[-1] for a in args), needle, p.stderr.strip()[:120]))
json.dump({"schema": "something-else"}, open(out + "/other.json", "w"))
p = subprocess.run([tb, "recommend", out + "/other.json"], capture_output=True, text=True)
t.check(p.returncode == 2 and "not a texbench results file" in p.stderr and "other.json" in p.stderr,
        "another JSON document: exit 2, what was expected (%s)" % p.stderr.strip()[:120])
t.finish("recommend")
PY

#!/bin/sh
# recommend.sh TEXBENCH OUTDIR - `texbench recommend` on results with known
# costs and qualities (written here, not measured): a tiny budget picks the
# cheapest variant, a huge one the best; a FAILing variant, however cheap
# and good, is never picked and is said; costs scale with the pixel count of
# --resolution; only variants of one scene are compared; filters cases with
# marked levels are left out; --min-quality bounds the FLIP, --budget-mb the
# memory; a FLIP difference within --same-flip is not worth a dearer variant;
# overlapping costs are a tie that goes to less memory; bad input is a usage
# error naming the file. Then on a real run (filtering on gl and vk): every
# pick and runner-up recomputed from the results by the stated rule
# (tests/picks.py, which make conformance runs on the whole decision suite)
# agrees.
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

refl = dict(object="sphere", view="front", mix="0.8", balls="off")
cases = [
    case("sem", "sem.cheap", "PASS", 0.5, 0.30, coords="per_vertex", **refl),
    case("cem_static", "cem.mid", "PASS", 2.0, 0.10, size="128", **refl),
    case("cem_static", "cem.best", "QUALITY_WARNING", 8.0, 0.05, size="1024", **refl),
    case("cem_static", "cem.broken", "FAIL", 0.1, 0.01, size="64", **refl),
    case("cem_static", "cem.torus", "PASS", 0.2, 0.01, size="128", object="torus", view="front", mix="0.8", balls="off"),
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

def family(d, scene="object=sphere view=front balls=off mix=0.8"):
    fams = d["devices"][0]["families"]
    f = [f for f in fams if f["family"] == "reflections" and f["scene"] == scene]
    return f[0] if f else None

d = rec("--budget-ms", "1")
if d:
    f = family(d)
    t.check(f and f["pick"]["case"] == "sem.cheap", "tiny budget (1 ms): the cheapest conformant variant (%s)"
            % (f and f["pick"]))
    t.check(f and f["candidates"] == 3, "the FAIL and the other scene's variant are not candidates (%s)"
            % (f and f["candidates"]))
    t.check(f and f.get("with_larger_budget", {}).get("case") == "cem.mid"
            and f["with_larger_budget"]["budget_ms_needed"] == 2,
            "the next budget step: the cheapest visibly better variant, cem.mid at 2 ms (%s)"
            % (f and f.get("with_larger_budget")))
    t.check(f and [x["case"] for x in f.get("left_out", [])] == ["cem.broken"]
            and f["left_out"][0]["status"] == "FAIL",
            "the FAILing variant is left out and said (%s)" % (f and f.get("left_out")))
    torus = family(d, "object=torus view=front balls=off mix=0.8")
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
    t.check(f and f["pick"]["case"] == "cem.best" and "sem.cheap" not in json.dumps({k: v for k, v in f.items() if k != "costs"}),
            "--min-quality 0.2 leaves sem.cheap (FLIP 0.30) out")
d = rec("--budget-ms", "0.01")
if d:
    f = family(d)
    t.check(f and f["pick"] is None and "nothing fits" in f["why"], "nothing fits 0.01 ms: said (%s)"
            % (f and f.get("why")))
# the margin, ties and memory: a scene of four filtering variants
flt = dict(view="floor", wrap="repeat")
def fcase(name, ms, lo, hi, flip, mem, status="PASS", **p):
    c = case("filters", name, status, ms, flip, **flt, **p)
    c["frame_ms"]["ci95"] = [lo, hi]
    c["memory_bytes"] = mem
    return c
cases2 = [fcase("f.trilinear", 0.31, 0.30, 0.32, 0.0520, 350000, min="linear_mipmap_linear"),
          fcase("f.aniso16", 7.6, 7.4, 7.8, 0.0500, 350000, min="linear_mipmap_linear", aniso="16"),
          fcase("f.bilinear", 0.30, 0.29, 0.315, 0.0525, 262144, min="linear_mipmap_nearest"),
          fcase("f.nomip", 0.25, 0.24, 0.26, 0.2000, 262144, min="linear"),
          fcase("f.big", 0.28, 0.27, 0.29, 0.0100, 64 << 20, min="linear_mipmap_linear", aniso="4")]
doc2 = dict(doc, cases=cases2)
path2 = out + "/results2.json"
json.dump(doc2, open(path2, "w"))
def rec2(*args):
    p = subprocess.run([tb, "recommend", path2, "--json"] + list(args), capture_output=True, text=True)
    t.check(p.returncode == 0, "recommend results2 %s: exit %d %s" % (args, p.returncode, p.stderr[:200]))
    return json.loads(p.stdout)["devices"][0]["families"][0] if p.returncode == 0 else None
f = rec2("--budget-ms", "10", "--budget-mb", "1")
t.check(f and f["pick"]["case"] == "f.bilinear" and f["best_quality"]["case"] == "f.aniso16",
        "aniso x16 (FLIP 0.0500, 7.6 ms) is not visibly better than the cheap ones: bilinear picked, x16 named "
        "the best quality (%s, %s)" % (f and f["pick"]["case"], f and f.get("best_quality")))
t.check(f and f["runner_up"]["case"] == "f.trilinear" and "tie" in f["runner_up"]["lost"]
        and "more memory" in f["runner_up"]["lost"],
        "trilinear's cost overlaps bilinear's: a tie, lost on memory (%s)" % (f and f.get("runner_up")))
t.check(f and "f.big" not in json.dumps({k: v for k, v in f.items() if k not in ("with_larger_budget", "costs")})
        and f.get("with_larger_budget", {}).get("case") == "f.big"
        and abs(f["with_larger_budget"].get("budget_mb_needed", 0) - 64) < 1e-9,
        "--budget-mb 1 leaves the 64 MiB variant out; the next step names the 64 MiB it needs (%s)"
        % (f and f.get("with_larger_budget")))
f = rec2("--budget-ms", "10")
t.check(f and f["pick"]["case"] == "f.big", "without a memory budget the visibly better 64 MiB variant is "
        "picked (%s)" % (f and f["pick"]["case"]))
f = rec2("--budget-ms", "10", "--budget-mb", "1", "--same-flip", "0.001")
t.check(f and f["pick"]["case"] == "f.aniso16", "with a margin of 0.001 the 0.002 better x16 is visible: picked "
        "(%s)" % (f and f["pick"]["case"]))
# two devices that disagree: on vk the better variant costs twice gl's and no longer fits 4 ms
two = []
for be, ms_b in (("gl", 3.0), ("vk", 6.0)):
    for name, ms, flip in (("f.a", 1.0, 0.05), ("f.b", ms_b, 0.02)):
        c = case("filters", name, "PASS", ms, flip, view="floor", wrap="repeat", min="linear")
        c["backend"] = be
        two.append(c)
doc3 = dict(doc, cases=two, backends=[{"name": b, "started": True, "caps": {"renderer": b}} for b in ("gl", "vk")])
json.dump(doc3, open(out + "/two.json", "w"))
p = subprocess.run([tb, "recommend", out + "/two.json", "--budget-ms", "4", "--json"], capture_output=True, text=True)
lines = json.loads(p.stdout)["disagreements"] if p.returncode == 0 else []
t.check(len(lines) == 1 and "on vk f.b costs 6.000 ms against 3.000 on gl: pick f.a (1.000 ms) there" in lines[0],
        "where devices disagree, the line says what the first's pick costs on the other (%s)" % lines)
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

# A real run: five filtering variants of one scene on gl and vk, measured;
# every pick and runner-up recomputed from it by the rule (tests/picks.py).
real = out + "/real"
variants = ["min=linear", "min=linear_mipmap_nearest", "min=linear_mipmap_linear",
            "min=linear_mipmap_linear:aniso=4", "min=linear_mipmap_linear:aniso=16"]
p = subprocess.run([tb, "run", "--backend", "gl,vk", "--trials", "1", "--frames", "5", "--warmup", "1", "--quiet",
                    "--out", real] + ["filters:levels=box:" + v for v in variants], capture_output=True, text=True)
t.check(p.returncode in (0, 1), "the real run (exit %d: %s)" % (p.returncode, p.stderr[-300:]))
res = json.load(open(real + "/results.json"))

for be in ("gl", "vk"):
    n = len([c for c in res["cases"] if c["backend"] == be and c["status"] in ("PASS", "QUALITY_WARNING")])
    t.check(n == 5, "%s: five conformant variants with costs, FLIP and memory (%d)" % (be, n))
# every pick and runner-up recomputed from the results by the stated rule
# (tests/picks.py: its scenes from texbench list, three budgets per scene,
# with and without a memory budget)
p = subprocess.run([sys.executable, sys.argv[3] + "/picks.py", tb, real + "/results.json"], capture_output=True,
                   text=True)
t.check(p.returncode == 0 and " 0 disagree" in p.stdout, "picks.py: %s" % (p.stdout + p.stderr)[-600:])

# texbench choose: the decision suite (here its filtering variants of linear
# minification, --case) run on gl at a size, then the recommendation; with a
# results file, only the recommendation, its costs scaled to --size.
p = subprocess.run([tb, "choose", "--backend", "gl", "--size", "128x96", "--out", out + "/choose", "--budget-ms",
                    "100", "--json", "--case", "filters.min_linear*", "--trials", "1", "--frames", "3", "--warmup",
                    "0"], capture_output=True, text=True)
doc = json.loads(p.stdout) if p.returncode == 0 else None  # with --json, the document alone
res = json.load(open(out + "/choose/results.json"))
t.check(p.returncode == 0 and res["environment"]["size"] == {"width": 128, "height": 96}
        and res["suite"]["name"] == "choose" and all("levels_box" in c["case"] for c in res["cases"]),
        "choose runs the decision suite at --size (%d cases, exit %d: %s)" % (len(res["cases"]), p.returncode,
                                                                            p.stderr[-200:]))
fam = doc and [f for f in doc["devices"][0]["families"] if f["family"] == "filtering"]
t.check(fam and fam[0]["pick"] and fam[0]["candidates"] == len(res["cases"]) >= 4 and doc["resolution"] == "128x96",
        "then recommends from what it measured: the filtering pick among %s (%s)"
        % (len(res["cases"]), fam and fam[0]["pick"]))
p = subprocess.run([tb, "choose", out + "/choose/results.json", "--size", "256x192", "--budget-ms", "100"],
                   capture_output=True, text=True)
t.check(p.returncode == 0 and "times 4.000" in p.stdout and "Running" not in p.stdout,
        "choose RESULTS.json: no run, the costs scaled to --size (%s)" % p.stdout[:160])
t.finish("recommend")
PY

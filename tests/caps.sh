#!/bin/sh
# caps.sh TEXBENCH OUTDIR - `texbench caps`: each backend's API, driver,
# texturing limits, features and probed formats in text and JSON (the
# null backend always starts; gl and vk where they do); with results, the
# techniques and variants that pass per backend, a planted FAIL listed with
# its reason; --compare lists exactly the fields that differ between two
# devices (one changed by hand here) and nothing for a device against
# itself; --compare --backend puts backends side by side; with vk the
# Vulkan devices are listed; bad input is a usage error naming the file or
# the value.
set -u
tb=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
"$tb" run --backend null,gl --frames 2 --warmup 1 --trials 1 --quiet --out "$out/run" \
	selftest:behaviour=pass selftest:behaviour=fail filters:min=linear >"$out/run.log" 2>&1
echo "texbench run: exit status $?"
python3 - "$tb" "$out" "$(dirname "$0")" <<'PY'
import json, subprocess, sys
tb, out = sys.argv[1], sys.argv[2]
sys.path.insert(0, sys.argv[3])
from results import Checks
t = Checks()

def caps(*args, code=0):
    p = subprocess.run([tb, "caps"] + list(args), capture_output=True, text=True)
    t.check(p.returncode == code, "caps %s: exit %d, want %d (%s)" % (" ".join(args), p.returncode, code,
                                                                    p.stderr.strip()[:160]))
    return p

p = caps("--backend", "null,gl,vk", "--json")
doc = json.loads(p.stdout) if p.returncode == 0 else {"backends": []}
open(out + "/caps.json", "w").write(p.stdout)
by = {b["name"]: b for b in doc["backends"]}
t.check(sorted(by) == ["gl", "null", "vk"] and doc.get("schema") == "texbench-caps/1",
        "one entry per backend asked (%s)" % sorted(by))
for name, b in by.items():
    if not b["started"]:
        t.check(name != "null" and b.get("reason"), "%s did not start, with the reason" % name)
        continue
    c = b["caps"]
    t.check(all(k in c for k in ("api", "api_version", "driver", "max_texture_size", "max_cube_size",
                                  "max_anisotropy", "max_lod_bias", "subtexel_bits", "mipmap_bits", "npot",
                                  "seamless_cube", "fixed_function", "timestamps", "timestamps_trusted")),
            "%s: API, driver, limits and features" % name)
    f = b["formats"]
    t.check(len(f) == 7 and all(v["ok"] for v in f.values()),
            "%s: the seven probed formats and operations work (%s)" % (name, {k: v["ok"] for k, v in f.items()}))
text = caps("--backend", "null").stdout
t.check("limits:" in text and "features:" in text and "formats:" in text and "render to a cube face yes" in text,
        "the text shows limits, features and formats")
p = caps("--backend", "null", "--results", out + "/run/results.json", "--json")
techs = json.loads(p.stdout).get("techniques", {}) if p.returncode == 0 else {}
st = techs.get("null", {}).get("selftest", {})
t.check(st.get("cases") == 2 and st.get("conformant") == 1 and
        [e["case"] for e in st.get("not_conformant", [])] == ["selftest.fail"],
        "with results: selftest on null is 1 of 2 conformant, the FAIL listed (%s)" % st)
txt = caps("--backend", "null", "--results", out + "/run/results.json").stdout
t.check("selftest" in txt and "1 of 2 cases" in txt and "FAIL selftest.fail" in txt,
        "the text lists the techniques that pass and the failing case")
# two devices: the same one with three fields changed by hand
other = json.loads(open(out + "/caps.json").read())
nul = [b for b in other["backends"] if b["name"] == "null"][0]
nul["caps"]["renderer"] = "another renderer"
nul["caps"]["max_anisotropy"] = 4
nul["formats"]["rgb8_texture"]["ok"] = False
json.dump(other, open(out + "/other.json", "w"))
p = caps("--compare", out + "/caps.json", out + "/other.json", "--json")
diffs = sorted(d["field"] for d in json.loads(p.stdout)["differences"]) if p.returncode == 0 else []
t.check(diffs == ["null.caps.max_anisotropy", "null.caps.renderer", "null.formats.rgb8_texture.ok"],
        "compare lists exactly the three changed fields (%s)" % diffs)
p = caps("--compare", out + "/caps.json", out + "/caps.json")
t.check("0 differences" in p.stdout, "a device against itself: no difference")
p = caps("--compare", out + "/caps.json", out + "/run/results.json", "--json")
t.check(p.returncode == 0, "compare takes a results file for either side")
caps("--compare", out + "/caps.json", out + "/missing.json", code=2)
p = caps("--compare", out + "/caps.json", "--json", code=2)
t.check("needs two files" in p.stderr and "caps.json" in p.stderr, "--compare with one file: what was expected")
# side by side, this machine's backends (tests/vk_devices.sh: vk against vk:swiftshader)
p = caps("--compare", "--backend", "null,null", "--json")
doc = json.loads(p.stdout) if p.returncode == 0 else {}
cmp = doc.get("comparison", {})
t.check(cmp.get("columns") == ["null", "null"] and cmp.get("differences") == 0 and
        {"started", "caps.renderer", "formats.rgba8_cube"} <= {r["field"] for r in cmp.get("rows", [])} and
        "vulkan" not in doc, "--compare --backend null,null: a row per capability, none differs, no Vulkan devices")
txt = caps("--compare", "--backend", "null,null").stdout
t.check("0 of " in txt and "capabilities differ" in txt, "the side-by-side text counts the differences")
p = caps("--compare", "--backend", "null", code=2)
t.check("two or more backends" in p.stderr, "side by side needs two backends")
p = caps("--backend", "null,vk", "--json")
vk = json.loads(p.stdout).get("vulkan", {}) if p.returncode == 0 else {}
t.check("icds" in vk and ("devices" in vk or "error" in vk), "with vk: the Vulkan devices (or why none) and the ICDs")
p = caps("--backend", "nosuch", code=2)
t.check("nosuch" in p.stderr, "an unknown backend is named")
p = caps("--results", out + "/caps.json", code=2)
t.check("not a texbench results file" in p.stderr, "--results with a caps file: what was expected")
t.finish("caps")
PY

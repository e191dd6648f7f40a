#!/bin/sh
# vk_devices.sh TEXBENCH OUTDIR - two Vulkan devices in one run (issue 20,
# section 1): vk:DEVICE names are checked; with SwiftShader's ICD present
# (Debian's chromium) texbench adds it to the loader's list and says so in
# the environment, plain vk still picks the system's own device (lavapipe
# here) and vk:swiftshader picks SwiftShader, each its own column in the
# results, the reports, expectations and shards; --device still picks plain
# vk's device; VK_ICD_FILENAMES and VK_DRIVER_FILES set by the user are
# respected (nothing added); vk:nosuch is NOT_SUPPORTED naming the devices
# found; caps --compare puts vk and vk:swiftshader side by side.
# Exit 77 (skipped) without SwiftShader's ICD or without any Vulkan device.
set -u
tb=$1
out=$2
icd=/usr/lib/chromium/vk_swiftshader_icd.json
rm -rf "$out"
mkdir -p "$out"
fails=0
bad_name() { # bad_name NAME: a usage error that names it
	msg=$("$tb" run --backend "gl,$1" --frames 1 --warmup 0 --out "$out/bad" --quiet filters:min=linear 2>&1)
	if [ $? -eq 2 ] && printf '%s' "$msg" | grep -qF "unknown backend '$1'"; then
		echo "ok   --backend $1 is a usage error naming it"
	else
		echo "FAIL --backend $1: want exit 2 naming it, got: $msg"
		fails=$((fails + 1))
	fi
}
bad_name "vk:"
bad_name "vk:a/b"
bad_name "vk:abcdefghijklmnopqrstuvwxyz0123456789"
[ "$fails" -eq 0 ] || exit 1
if [ ! -f "$icd" ]; then
	echo "SKIP: $icd is absent (SwiftShader comes with Debian's chromium)"
	exit 77
fi
if ! "$tb" caps --backend vk --json | python3 -c 'import json,sys; sys.exit(0 if json.load(sys.stdin)["backends"][0]["started"] else 1)'; then
	echo "SKIP: no Vulkan device starts here"
	exit 77
fi
run() { # run DIR [ENV=VALUE...] -- ARGS...: a short run, its log beside it
	dir=$1
	shift
	env "$@" --frames 2 --warmup 1 --trials 1 --no-quality --quiet --out "$out/$dir" >"$out/$dir.log" 2>&1
	echo "texbench run ($dir): exit status $?"
}
cases="filters:min=linear filters:min=nearest"
printf 'vk:swiftshader,filters.min_nearest.*,FAIL,an expectation for the second device alone\n' >"$out/expect.txt"
# shellcheck disable=SC2086 # the case specs are words
run main "$tb" run --backend vk,vk:swiftshader,vk:nosuch --expect "$out/expect.txt" $cases
# shellcheck disable=SC2086
run shard1 "$tb" run --backend vk,vk:swiftshader --shard 1/2 $cases
# shellcheck disable=SC2086
run shard2 "$tb" run --backend vk,vk:swiftshader --shard 2/2 $cases
"$tb" merge "$out/shard1/results.json" "$out/shard2/results.json" --out "$out/merged" --quiet >"$out/merge.log" 2>&1
echo "texbench merge: exit status $?"
"$tb" report "$out/main/results.json" --csv "$out/main.csv" --junit "$out/main.xml" --html "$out/main.html" \
	>"$out/report.log" 2>&1
echo "texbench report: exit status $?"
"$tb" compare "$out/main/results.json" "$out/merged/results.json" --json "$out/compare.json" >"$out/compare.log" 2>&1
echo "texbench compare: exit status $?"
# plain vk with --device; the user's own VK_ADD_DRIVER_FILES kept, ours appended
run device "$tb" run --backend vk --device swiftshader filters:min=linear
run user_add VK_ADD_DRIVER_FILES=/nonexistent/other_icd.json "$tb" run --backend null selftest:behaviour=pass
# the user's restriction to SwiftShader: nothing added, plain vk is SwiftShader
run restricted VK_ICD_FILENAMES="$icd" "$tb" run --backend vk,vk:llvmpipe filters:min=linear
python3 - "$tb" "$out" "$icd" "$(dirname "$0")" <<'PY'
import glob, json, os, subprocess, sys
tb, out, icd = sys.argv[1], sys.argv[2], sys.argv[3]
sys.path.insert(0, sys.argv[4])
from results import Checks
t = Checks()

def load(path):
    try:
        return json.load(open(path))
    except (OSError, ValueError) as e:
        t.check(False, "%s: %s" % (path, e))
        return {"cases": [], "backends": [], "environment": {}}

def texbench(args, env=None, code=0):
    e = dict(os.environ)
    e.update(env or {})
    p = subprocess.run([tb] + args, capture_output=True, text=True, env=e)
    t.check(p.returncode == code, "texbench %s: exit %d, want %d (%s)" % (" ".join(args), p.returncode, code,
                                                                         p.stderr.strip()[:200]))
    return p

# the devices, as caps and list show them
p = texbench(["caps", "--backend", "vk,vk:swiftshader", "--json"])
doc = json.loads(p.stdout) if p.returncode == 0 else {}
vk = doc.get("vulkan", {})
devs = vk.get("devices", [])
ss = [d for d in devs if d["backend"] == "vk:swiftshader"]
default = [d for d in devs if d["default"]]
t.check(len(ss) == 1 and ss[0]["added"] and "SwiftShader" in ss[0]["name"] and ss[0]["type"] == "cpu",
        "caps lists SwiftShader as vk:swiftshader, from the added ICD (%s)" % devs)
t.check(len(default) == 1 and not default[0]["added"], "the default device is not from the added ICD (%s)" % default)
gpus = [d for d in devs if d["type"].endswith("-gpu")]
if not gpus and any("llvmpipe" in d["name"] for d in devs):
    t.check(default and "llvmpipe" in default[0]["name"], "no GPU: the default is lavapipe (%s)" % default)
t.check(vk.get("icds", {}).get("added") == [icd] and "VK_ADD_DRIVER_FILES" in vk.get("icds", {}).get("note", ""),
        "caps says the ICD was added to VK_ADD_DRIVER_FILES (%s)" % vk.get("icds"))
by = {b["name"]: b for b in doc.get("backends", [])}
ren = {n: (b.get("caps") or {}).get("renderer", "") for n, b in by.items()}
t.check(default and ren.get("vk") == default[0]["name"] and "SwiftShader" in ren.get("vk:swiftshader", ""),
        "caps: vk is the default device, vk:swiftshader SwiftShader (%s)" % ren)
if ss:
    p = texbench(["caps", "--backend", "vk:%d" % ss[0]["index"], "--json"])
    b = json.loads(p.stdout)["backends"][0] if p.returncode == 0 else {}
    t.check("SwiftShader" in (b.get("caps") or {}).get("renderer", ""), "vk:INDEX picks by index (%s)" % b.get("name"))
text = texbench(["list"]).stdout
t.check("vk:swiftshader" in text and "vk (the default)" in text and "SwiftShader Device" in text and
        "added" in text, "texbench list shows the devices, their backend names and the default")
text = texbench(["caps", "--backend", "vk,vk:swiftshader"]).stdout
t.check("Vulkan devices" in text and "vk:swiftshader" in text, "texbench caps shows the devices")

# side by side
p = texbench(["caps", "--compare", "--backend", "vk,vk:swiftshader", "--json"])
cmp = json.loads(p.stdout).get("comparison", {}) if p.returncode == 0 else {}
rows = {r["field"]: r for r in cmp.get("rows", [])}
t.check(cmp.get("columns") == ["vk", "vk:swiftshader"] and rows.get("caps.renderer", {}).get("differs") and
        not rows.get("caps.api", {}).get("differs") and "formats.rgba8_cube" in rows and
        cmp.get("differences") == sum(r["differs"] for r in rows.values()) > 0,
        "caps --compare --backend vk,vk:swiftshader: a column each, a row per capability, differences marked (%s)"
        % {k: r["differs"] for k, r in rows.items()})
text = texbench(["caps", "--compare", "--backend", "vk,vk:swiftshader"]).stdout
lines = text.splitlines()
head = [l for l in lines if l.strip().startswith("capability")]
t.check(head and "vk:swiftshader" in head[0] and any(l.startswith("* caps.renderer") for l in lines) and
        any(l.startswith("  caps.api ") for l in lines) and "capabilities differ" in text,
        "the text table: both columns, the renderer row marked, the API row not")
texbench(["caps", "--compare", "--backend", "vk"], code=2)

# one run, three vk columns
d = load(out + "/main/results.json")
cols = {}
for c in d["cases"]:
    cols.setdefault(c["backend"], []).append(c)
t.check(sorted(cols) == ["vk", "vk:nosuch", "vk:swiftshader"] and all(len(v) == 2 for v in cols.values()),
        "the run has a column per vk backend, each with both cases (%s)" % {k: len(v) for k, v in cols.items()})
bren = {b["name"]: (b.get("caps") or {}).get("renderer") for b in d["backends"]}
t.check(default and bren.get("vk") == default[0]["name"] and "SwiftShader" in (bren.get("vk:swiftshader") or ""),
        "results' backends: vk on the default device, vk:swiftshader on SwiftShader (%s)" % bren)
for be in ("vk", "vk:swiftshader"):
    t.check(all(c["status"] not in ("NOT_SUPPORTED", "CRASH", "INTERNAL_ERROR", "TIMEOUT") and c["gpu_ms"] is not None
                for c in cols.get(be, [])),
            "%s: the cases ran, with GPU times (%s)" % (be, [(c["status"], c["gpu_ms"]) for c in cols.get(be, [])]))
ns = cols.get("vk:nosuch", [])
t.check(ns and all(c["status"] == "NOT_SUPPORTED" and "nosuch" in c["reason"] and "SwiftShader" in c["reason"] and
                   "vk:swiftshader" in c["reason"] for c in ns),
        "vk:nosuch: NOT_SUPPORTED, naming the devices found (%s)" % (ns[0]["reason"] if ns else None))
env = d["environment"]
t.check(env.get("vulkan_icds_added") == [icd] and icd in env.get("driver_variables", {}).get("VK_ADD_DRIVER_FILES", ""),
        "environment: vulkan_icds_added names SwiftShader's ICD, on VK_ADD_DRIVER_FILES (%s, %s)"
        % (env.get("vulkan_icds_added"), env.get("vulkan_icds_note")))
t.check(os.path.isdir(out + "/main/images/vk_swiftshader") or
        all(c["status"] == "PASS" for c in cols.get("vk:swiftshader", [])),
        "vk:swiftshader's images have a folder of their own")
ruled = sorted((c["backend"], c["case"].split(".")[1]) for c in d["cases"] if c.get("expectation"))
t.check(ruled == [("vk:swiftshader", "min_nearest")],
        "--expect: the vk:swiftshader rule reaches that column's case alone (%s)" % ruled)

# reports, shards and compare see the column
csv = open(out + "/main.csv").read() if os.path.exists(out + "/main.csv") else ""
xml = open(out + "/main.xml").read() if os.path.exists(out + "/main.xml") else ""
html = open(out + "/main.html").read() if os.path.exists(out + "/main.html") else ""
t.check("vk:swiftshader" in csv and "vk:swiftshader" in xml and "vk:swiftshader" in html,
        "csv, junit and html have the vk:swiftshader column")
m = load(out + "/merged/results.json")
t.check(sorted({c["backend"] for c in m["cases"]}) == ["vk", "vk:swiftshader"] and len(m["cases"]) == 4 and
        sorted(b["name"] for b in m["backends"]) == ["vk", "vk:swiftshader"],
        "two shards merged: both columns, every case (%s)" % [(c["backend"], c["case"]) for c in m["cases"]])
cj = load(out + "/compare.json") if os.path.exists(out + "/compare.json") else {}
t.check("vk:swiftshader" in json.dumps(cj), "compare names the vk:swiftshader column")

# --device for plain vk; the user's VK_ADD_DRIVER_FILES kept
d = load(out + "/device/results.json")
t.check([(c["backend"], "SwiftShader" in (b.get("caps") or {}).get("renderer", ""))
         for c in d["cases"] for b in d["backends"]] == [("vk", True)],
        "--device swiftshader picks plain vk's device")
d = load(out + "/user_add/results.json")
t.check(d["environment"].get("driver_variables", {}).get("VK_ADD_DRIVER_FILES") == "/nonexistent/other_icd.json:" + icd,
        "the user's VK_ADD_DRIVER_FILES kept, SwiftShader's appended (%s)"
        % d["environment"].get("driver_variables", {}).get("VK_ADD_DRIVER_FILES"))

# the user's restriction respected
d = load(out + "/restricted/results.json")
env = d["environment"]
bren = {b["name"]: ((b.get("caps") or {}).get("renderer"), b.get("reason")) for b in d["backends"]}
t.check(env.get("vulkan_icds_added") == [] and "VK_ICD_FILENAMES" in env.get("vulkan_icds_note", "") and
        "VK_ADD_DRIVER_FILES" not in env.get("driver_variables", {}),
        "VK_ICD_FILENAMES set: nothing added, and the environment says why (%s)" % env.get("vulkan_icds_note"))
t.check("SwiftShader" in (bren.get("vk", ("", ""))[0] or "") and "VK_ICD_FILENAMES" in (bren.get("vk:llvmpipe", ("", ""))[1] or ""),
        "VK_ICD_FILENAMES=SwiftShader: vk is SwiftShader, the only device; vk:llvmpipe does not start and says why (%s)"
        % bren)
lvp = sorted(glob.glob("/usr/share/vulkan/icd.d/lvp_icd*.json"))
if lvp:
    p = texbench(["caps", "--backend", "vk,vk:swiftshader", "--json"], env={"VK_DRIVER_FILES": lvp[0]})
    doc = json.loads(p.stdout) if p.returncode == 0 else {}
    by = {b["name"]: b for b in doc.get("backends", [])}
    t.check(doc.get("vulkan", {}).get("icds", {}).get("added") == [] and
            "VK_DRIVER_FILES" in doc.get("vulkan", {}).get("icds", {}).get("note", "") and
            "llvmpipe" in (by.get("vk", {}).get("caps") or {}).get("renderer", "") and
            not by.get("vk:swiftshader", {}).get("started", True),
            "VK_DRIVER_FILES=lavapipe: nothing added, vk is lavapipe, vk:swiftshader does not start (%s)"
            % doc.get("vulkan"))
t.finish("vk_devices")
PY
py=$?
exit $py

#!/bin/sh
# conformance.sh TEXBENCH OUTDIR [SUITE] - a short conformance run (3 timed
# frames) of the default suite on gl, gl:egl, gl:compat and vk, or of the
# full suite (SUITE=full) on gl and vk: nothing FAILs, every case of every
# technique ran on every backend (fixed-function variants NOT_SUPPORTED
# outside gl:compat, seamless=off on vk, with the reason), gl:egl gives gl's verdicts, vk has
# GPU times; every conformant case has quality figures (the full suite runs
# with --no-quality: none, except the anisotropic cases whose verdict needs
# them). Prints the run's wall time.
set -u
tb=$1
out=$2
suite=${3:-default}
backends=gl,gl:egl,gl:compat,vk
[ "$suite" = full ] && backends=gl,vk
rm -rf "$out"
start=$(date +%s)
# the full suite checks verdicts only: its quality figures (more than half
# its time) are skipped where no verdict needs them
quality=
[ "$suite" = full ] && quality=--no-quality
"$tb" run --suite "$suite" --backend "$backends" --frames 3 --warmup 1 --out "$out" --quiet $quality
rc=$?
echo "texbench exit status $rc after $(($(date +%s) - start)) s ($suite suite on $backends)"
python3 - "$out/results.json" "$backends" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
backends = sys.argv[2].split(",")
cases = d["cases"]
bad = []
by = {}
def fixed_elsewhere(c):
    """NOT_SUPPORTED where the rules say so: the fixed-function stage outside
    gl:compat; seamless cube filtering switched off on Vulkan (no switch)."""
    if c["status"] != "NOT_SUPPORTED":
        return False
    if c["params"].get("variant") == "fixed" and c["backend"] != "gl:compat":
        return "gl:compat" in c["reason"]
    return c["params"].get("seamless") == "off" and c["backend"] == "vk" and "seamless" in c["reason"]
for c in cases:
    by.setdefault(c["backend"], {})[c["case"]] = c["status"]
    if c["status"] not in ("PASS", "QUALITY_WARNING") and not fixed_elsewhere(c):
        bad.append("%s %s: %s %s" % (c["backend"], c["case"], c["status"], c["reason"]))
names = set(by.get("gl", {}))
for be in backends:
    if set(by.get(be, {})) != names or not names:
        bad.append("backend %s ran %d cases, gl ran %d" % (be, len(by.get(be, {})), len(names)))
for n in names:
    if "gl:egl" in backends and by["gl"][n] != by.get("gl:egl", {}).get(n):
        bad.append("%s: gl says %s, gl:egl says %s" % (n, by["gl"][n], by.get("gl:egl", {}).get(n)))
for c in cases:
    if c["backend"] == "vk" and c["gpu_ms"] is None and c["frame_ms"] is not None:
        bad.append("vk %s: no GPU time" % c["case"])
    if c["backend"] == "gl" and c["gpu_ms"] is not None:
        bad.append("gl %s: GPU time from an untrusted timer" % c["case"])
# the full suite's --no-quality: figures skipped, except where the
# anisotropy verdict needs them (anisotropic cases over real mipmaps)
full = "--no-quality" in d["environment"]["command"]
for c in cases:
    q = c.get("quality") or {}
    needs = "anisotropy_quality" in (c.get("metrics") or {})
    if full and not needs and c["status"] in ("PASS", "QUALITY_WARNING") and "--no-quality" not in q.get("why", ""):
        bad.append("%s %s: quality figures computed under --no-quality (%s)" % (c["backend"], c["case"], q))
    if (not full or needs) and c["status"] in ("PASS", "QUALITY_WARNING") and q.get("flip_mean") is None:
        bad.append("%s %s: no quality figures (%s)" % (c["backend"], c["case"], q.get("why")))
if full and not any("anisotropy_quality" in (c.get("metrics") or {}) and (c.get("quality") or {}).get("flip_mean")
                    is not None for c in cases):
    bad.append("--no-quality: no anisotropic case kept its figures for the anisotropy verdict")
for b in bad:
    print("FAIL", b)
counts = {}
for c in cases:
    counts.setdefault(c["backend"], {}).setdefault(c["status"], 0)
    counts[c["backend"]][c["status"]] += 1
for be in backends:
    print("%s: %s" % (be, ", ".join("%s %d" % kv for kv in sorted(counts.get(be, {}).items()))))
print("%d cases on %d backends, %d problems" % (len(names), len(by), len(bad)))
sys.exit(1 if bad else 0)
PY
py=$?
test "$rc" -eq 0 -a "$py" -eq 0

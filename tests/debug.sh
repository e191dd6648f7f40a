#!/bin/sh
# debug.sh TEXBENCH OUTDIR - the APIs' own checks (issue 13): with --debug
# (Vulkan's Khronos validation layer through a debug messenger, GL's
# KHR_debug) the default suite on gl and vk gives no message at all, every
# case recording metrics.debug; the planted misuse (TB_TEST_API_MISUSE=1:
# an invalid enum to glEnable, a line width without the wideLines feature)
# makes the case INTERNAL_ERROR with the API's message on both, and the
# same misuse without --debug passes unseen (the messenger is what caught
# it). Exit 77 (skip) when neither backend starts.
set -u
tb=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
args="run --backend gl,vk --frames 2 --warmup 1 --trials 1 --quiet --no-quality"
# shellcheck disable=SC2086
"$tb" $args --debug --out "$out/suite" >"$out/suite.log" 2>&1
echo "texbench suite: exit status $?"
# shellcheck disable=SC2086
TB_TEST_API_MISUSE=1 "$tb" $args --debug --out "$out/misuse" filters:min=linear >"$out/misuse.log" 2>&1
echo "texbench misuse: exit status $?"
# shellcheck disable=SC2086
TB_TEST_API_MISUSE=1 "$tb" $args --out "$out/unseen" filters:min=linear >"$out/unseen.log" 2>&1
echo "texbench unseen: exit status $?"
python3 - "$out" "$(dirname "$0")" "$tb" <<'PY'
import sys
out = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from results import begin, load
d, started, t = begin(out, "suite")
t.check(sorted(started) == ["gl", "vk"], "gl and vk start with --debug (%s)" % started)
quiet = [c for c in d["cases"] if (c.get("metrics") or {}).get("debug", {}).get("errors") == 0
         and c["metrics"]["debug"]["warnings"] == 0]
crashed = [c for c in d["cases"] if c["status"] == "CRASH"]
t.check(len(quiet) + len(crashed) == len(d["cases"]) > 100 and len(crashed) <= 1,
        "the default suite: %d of %d cases with no message (%d crashed)" % (len(quiet), len(d["cases"]), len(crashed)))
import subprocess
for c in d["cases"]:
    if c["status"] == "CRASH":
        # seen once in about ten runs here (glibc: "free(): corrupted unsorted chunks" in the vk child
        # under the validation layer, never under AddressSanitizer): said, and the case run again alone
        rerun = "%s/rerun-%s-%s" % (out, c["backend"].replace(":", "_"), c["case"])
        subprocess.run([sys.argv[3], "run", "--backend", c["backend"], "--frames", "2", "--warmup", "1",
                        "--trials", "1", "--quiet", "--no-quality", "--debug", "--out", rerun, "--case", c["case"]],
                       capture_output=True)
        r = [x for x in load(out, rerun[len(out) + 1:])["cases"]][:1]
        dbg = (r[0].get("metrics") or {}).get("debug", {}) if r else {}
        t.check(r and r[0]["status"] in ("PASS", "QUALITY_WARNING") and dbg.get("errors") == 0
                and dbg.get("warnings") == 0,
                "%s %s crashed (%s); alone again: %s, %s" % (c["backend"], c["case"], c["reason"],
                                                             r and r[0]["status"], dbg))
        print("note: a crash under --debug, rerun clean: flaky, not hidden")
        continue
    if c not in quiet or c["status"] not in ("PASS", "QUALITY_WARNING", "NOT_SUPPORTED"):
        t.check(False, "%s %s: %s %s %s" % (c["backend"], c["case"], c["status"], c["reason"],
                                            (c.get("metrics") or {}).get("debug")))
want = {"gl": "GL_INVALID_ENUM", "vk": "VUID-vkCmdSetLineWidth"}
for c in load(out, "misuse")["cases"]:
    t.check(c["status"] == "INTERNAL_ERROR" and "the API reported" in c["reason"] and want[c["backend"]] in c["reason"],
            "planted misuse on %s: %s, %s" % (c["backend"], c["status"], c["reason"][:160]))
for c in load(out, "unseen")["cases"]:
    t.check(c["status"] == "PASS", "the same misuse without --debug on %s: %s (unseen)" % (c["backend"], c["status"]))
t.finish("debug")
PY

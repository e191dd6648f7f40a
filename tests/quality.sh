#!/bin/sh
# quality.sh TEXBENCH OUTDIR DEFECTS_DIR - quality against the ideal (issue 8,
# sections 3 and 4) on gl and vk:
# - every case of the default suite (filters, texenv, the mipmaps) carries
#   "quality" with PSNR, SSIM and FLIP (or the reason it has none);
# - on the receding floor with real mipmaps (levels=box) FLIP orders as
#   graphics people know it does: anisotropic x16 < trilinear < bilinear
#   with the nearest level < no mipmaps, and PSNR the other way round;
# - the ideal is made once per case (gl) and read back from the run's cache
#   (vk), giving the same figures;
# - the anisotropy verdict passes the driver's own anisotropic filter and
#   FAILs a planted one that ignores mipmaps (TB_DEFECT_ANISO_LEVEL0_TAPS:
#   level 0 with N taps one texel apart), which the lookup rules alone let
#   through: its only reason is "anisotropic filtering aliases";
# - where the ideal cannot be made (withheld by TB_TEST_NO_IDEAL) the
#   verdict is not reached and says so: metrics.anisotropy_quality with
#   "pass" null and "skipped" the reason, the case's reason, summary.md
#   and report.html; never a silent PASS.
# Exit 77 (skip) when neither backend starts.
set -u
tb=$1
out=$2
defects=$3
rm -rf "$out"
"$tb" run --backend gl,vk --frames 2 --warmup 1 --trials 1 --out "$out/clean" --quiet filters texenv mipmap_auto \
	mipmap_manual
echo "texbench (clean) exit status $?"
"$tb" run --backend gl,vk --frames 2 --warmup 1 --trials 1 --out "$out/planted" --quiet \
	--shader-dir "$defects" --define TB_DEFECT_ANISO_LEVEL0_TAPS \
	filters:min=linear_mipmap_linear:aniso=16:levels=box
echo "texbench (planted) exit status $?"
TB_TEST_NO_IDEAL=1 "$tb" run --backend gl,vk --frames 2 --warmup 1 --trials 1 --out "$out/no_ideal" --quiet \
	filters:min=linear_mipmap_linear:aniso=16:levels=box
echo "texbench (no ideal) exit status $?"
"$tb" report "$out/no_ideal/results.json" --html "$out/no_ideal/report.html" --markdown "$out/no_ideal/summary.md"
python3 - "$out/clean/results.json" "$out/planted/results.json" "$out/no_ideal" <<'PY'
import json, sys
clean = json.load(open(sys.argv[1]))
planted = json.load(open(sys.argv[2]))
no_ideal_dir = sys.argv[3]
started = [b["name"] for b in clean["backends"] if b["started"]]
if not started:
    print("skip: neither gl nor vk started")
    sys.exit(77)
bad = []
def fail(msg):
    print("FAIL " + msg)
    bad.append(msg)

# every case: the three figures, or why not
for c in clean["cases"]:
    q = c.get("quality")
    if q is None:
        fail("%s %s: no quality" % (c["backend"], c["case"]))
    elif c["status"] in ("PASS", "QUALITY_WARNING", "FAIL") and q.get("flip_mean") is None:
        fail("%s %s: no figures (%s)" % (c["backend"], c["case"], q.get("why")))
    elif q.get("flip_mean") is not None:
        if not (0 <= q["flip_mean"] <= 1 and 0 < q["ssim"] <= 1) or \
           (q["psnr_db"] is None and not q.get("psnr_equal")):
            fail("%s %s: figures out of range: %s" % (c["backend"], c["case"], q))

ladder = ["filters.min_linear_mipmap_linear.mag_linear.repeat.pot.aniso16.levels_box",
          "filters.min_linear_mipmap_linear.mag_linear.repeat.pot.levels_box",
          "filters.min_linear_mipmap_nearest.mag_linear.repeat.pot.levels_box",
          "filters.min_linear.mag_linear.repeat.pot.levels_box"]
got = {(c["backend"], c["case"]): c for c in clean["cases"]}
for be in ("gl", "vk"):
    if be not in started:
        fail("%s did not start" % be)
        continue
    rows = [got.get((be, n)) for n in ladder]
    if None in rows:
        fail("%s: a case of the ladder did not run" % be)
        continue
    flip = [r["quality"]["flip_mean"] for r in rows]
    psnr = [r["quality"]["psnr_db"] for r in rows]
    print("%s FLIP  aniso16 %.4f < trilinear %.4f < nearest level %.4f < no mipmaps %.4f" % ((be,) + tuple(flip)))
    print("%s PSNR  aniso16 %.2f > trilinear %.2f > nearest level %.2f > no mipmaps %.2f" % ((be,) + tuple(psnr)))
    if not all(flip[i] < flip[i + 1] for i in range(3)):
        fail("%s: FLIP out of order: %s" % (be, flip))
    if not all(psnr[i] > psnr[i + 1] for i in range(3)):
        fail("%s: PSNR out of order: %s" % (be, psnr))
    if be == "vk":  # gl made each ideal, vk read it back from the run's cache
        gl_rows = [got.get(("gl", n)) for n in ladder]
        check_cache = all(r["quality"]["ideal_cached"] for r in rows) and None not in gl_rows and \
            all(abs(r["quality"]["flip_mean"] - g["quality"]["flip_mean"]) < 0.005 for r, g in zip(rows, gl_rows))
        if not check_cache:
            fail("vk: the cached ideal does not give gl's figures: %s against %s"
                 % (flip, [g and g["quality"]["flip_mean"] for g in gl_rows]))
    aq = rows[0].get("metrics", {}).get("anisotropy_quality")
    if not aq or not aq["pass"] or rows[0]["status"] == "FAIL":
        fail("%s: the driver's anisotropic filter fails the verdict: %s" % (be, rows[0]["reason"]))

for c in planted["cases"]:
    why = c["reason"]
    v = c.get("verify") or {}
    print("planted %s: %s (%s)" % (c["backend"], c["status"], why))
    if c["status"] != "FAIL" or "anisotropic filtering aliases: worse than trilinear in rows" not in why:
        fail("%s: the planted aliasing filter was not caught by the verdict" % c["backend"])
    elif v.get("failed_pixels", 1) != 0:
        fail("%s: the lookup rules already fail it (%d pixels): the verdict is not what caught it"
             % (c["backend"], v.get("failed_pixels")))
if len(planted["cases"]) != len(started):
    fail("planted: %d results for %d backends" % (len(planted["cases"]), len(started)))

# the ideal withheld: the verdict cannot be reached, and every place says so
no_ideal = json.load(open(no_ideal_dir + "/results.json"))
md = open(no_ideal_dir + "/summary.md").read()
html = open(no_ideal_dir + "/report.html").read()
for c in no_ideal["cases"]:
    aq = (c.get("metrics") or {}).get("anisotropy_quality")
    print("no ideal %s: %s (%s); anisotropy_quality %s" % (c["backend"], c["status"], c["reason"], aq))
    if not aq or aq.get("pass", False) is not None or "withheld" not in aq.get("skipped", ""):
        fail("%s: no ideal, yet metrics.anisotropy_quality does not say the verdict was skipped: %s" % (c["backend"], aq))
    if "the anisotropy verdict was not reached: the ideal: withheld" not in c["reason"]:
        fail("%s: no ideal, yet the reason does not say the verdict was not reached: '%s'" % (c["backend"], c["reason"]))
    if "| %s | %s | %s (anisotropy verdict not reached) |" % (c["case"], c["backend"], c["status"]) not in md:
        fail("%s: summary.md does not list the case whose verdict was not reached" % c["backend"])
    if "<li>%s on %s: the ideal: withheld" % (c["case"], c["backend"]) not in html:
        fail("%s: report.html's summary does not list the case whose verdict was not reached" % c["backend"])
if len(no_ideal["cases"]) != len(started):
    fail("no ideal: %d results for %d backends" % (len(no_ideal["cases"]), len(started)))
if '<span class="skip">anisotropy verdict not reached</span>' not in html:
    fail("report.html's matrix does not mark the verdicts not reached")
print("quality: %d problems" % len(bad))
sys.exit(1 if bad else 0)
PY

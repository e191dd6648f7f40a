#!/bin/sh
# report.sh TEXBENCH OUTDIR - the report writers (issue 11): a run on gl and
# vk with planted statuses (selftest: FAIL, CRASH, INTERNAL_ERROR,
# NOT_SUPPORTED, QUALITY_WARNING; cem_static's swapped faces: FAIL) and a
# case of each technique family (two filters of one scene: a Pareto front) writes, with --report, JUnit XML whose
# suites, failures, errors and skips match the results, a CSV with a row
# per case and backend and the results' figures, a Markdown summary and
# report.html. `texbench report` on two results files (the second moved
# "from another machine": its image paths point nowhere) gives a column
# per device and still finds the images, markup and an unknown status in
# a file are escaped (HTML) and an error (JUnit); bad files exit 2 naming the file
# while the good ones are still reported. report_browser.sh then loads
# the HTML in Chromium. Exit 77 (skip) when neither backend starts.
set -u
tb=$1
out=$2
rm -rf "$out"
"$tb" run --backend gl,vk --frames 3 --warmup 1 --trials 1 --quiet --out "$out/run" --report "$out/report" \
	selftest:behaviour=pass selftest:behaviour=fail selftest:behaviour=crash selftest:behaviour=error \
	selftest:behaviour=unsupported selftest:behaviour=validate_warning cem_static:defect=swap_faces \
	filters:min=linear:levels=box filters:min=linear_mipmap_linear:levels=box sem:object=torus mipmap_auto:size=61x37 texenv:mode=modulate \
	bump:mesh=plane >"$out.log" 2>&1
echo "texbench run --report: exit status $? (1 expected: planted failures)"
cat "$out.log"
# what the report's "What to use" section must show (report_browser.sh checks it in the DOM)
"$tb" recommend "$out/run/results.json" --json >"$out/recommend.json" 2>&1
python3 - "$out" "$(dirname "$0")" "$tb" <<'PY'
import csv, json, math, os, re, shutil, subprocess, sys
import xml.etree.ElementTree as ET
sys.path.insert(0, sys.argv[2])
from results import begin
out, tb = sys.argv[1], sys.argv[3]
d, started, t = begin(out, "run")
check = t.check
rep = out + "/report"
log = open(out + ".log").read()
check("report: %s/report.html" % rep in log, "the run prints where report.html is")
cases = d["cases"]
by = {}
for c in cases:
    by.setdefault(c["backend"], []).append(c)
check(sorted(by) == sorted(started) and len(started) == 2, "results on gl and vk (%s)" % sorted(by))

# JUnit: a suite per backend, the counts from the results, the planted statuses as elements
root = ET.parse(rep + "/junit.xml").getroot()
suites = {s.get("name"): s for s in root.iter("testsuite")}
check(sorted(suites) == sorted(by), "junit: a testsuite per backend (%s)" % sorted(suites))
kind = {"FAIL": "failure", "CRASH": "error", "TIMEOUT": "error", "INTERNAL_ERROR": "error", "NOT_SUPPORTED": "skipped"}
for be, cs in by.items():
    s = suites.get(be)
    if s is None:
        continue
    want = {k: sum(kind.get(c["status"]) == k for c in cs) for k in ("failure", "error", "skipped")}
    got = {k: int(s.get(k + "s" if k != "skipped" else k)) for k in ("failure", "error", "skipped")}
    check(got == want and int(s.get("tests")) == len(cs), "junit %s: %d tests, %s (results: %s)" % (be, int(s.get("tests")), got, want))
    check(want["failure"] >= 2 and want["error"] >= 2 and want["skipped"] >= 1,
          "junit %s: the planted FAILs, CRASH, INTERNAL_ERROR and NOT_SUPPORTED are there" % be)
    tcs = {tc.get("name"): tc for tc in s.iter("testcase")}
    for c in cs:
        tc = tcs.get(c["case"])
        el = [e for e in (tc if tc is not None else []) if e.tag in ("failure", "error", "skipped")]
        wanted = kind.get(c["status"])
        check(tc is not None and [e.tag for e in el] == ([wanted] if wanted else [])
              and all(e.get("message") == c["reason"] for e in el),
              "junit %s %s: %s as %s" % (be, c["case"], c["status"], [e.tag for e in el]))

# CSV: a row per case and backend with the results' figures
rows = list(csv.DictReader(open(rep + "/results.csv", newline="")))
check(len(rows) == len(cases), "csv: %d rows for %d results" % (len(rows), len(cases)))
index = {(r["backend"], r["case"]): r for r in rows}
def same(text, v):
    if v is None:
        return text == ""
    return text != "" and abs(float(text) - v) <= 1e-4 * max(1, abs(v))
for c in cases:
    r = index.get((c["backend"], c["case"]))
    fm, q = c.get("frame_ms") or {}, c.get("quality") or {}
    psnr_ok = r is not None and ((r["psnr_db"] == "inf") if q.get("psnr_equal") else same(r["psnr_db"], q.get("psnr_db")))
    stable = "" if "stable" not in c else ("true" if c["stable"] else "false")
    check(r is not None and r["status"] == c["status"] and same(r["median_ms"], fm.get("median"))
          and same(r["p5_ms"], fm.get("p5")) and same(r["p95_ms"], fm.get("p95")) and r["stable"] == stable
          and psnr_ok and same(r["ssim"], q.get("ssim")) and same(r["flip_mean"], q.get("flip_mean"))
          and r["reason"] == c["reason"],
          "csv %s %s: %s" % (c["backend"], c["case"], r and {k: r[k] for k in ("status", "median_ms", "psnr_db", "flip_mean")}))

# Markdown: the table with a row per backend, the planted failure listed
md = open(rep + "/summary.md").read()
check("| backend | device |" in md and all("| %s |" % be in md for be in by), "markdown: a summary row per backend")
check("| selftest.fail |" in md and "| selftest.crash |" in md, "markdown: the failing cases listed")

# Two results files, the second from "another machine": a column per device, images found beside it
other = out + "/elsewhere/results"
shutil.copytree(out + "/run", other)
od = json.load(open(other + "/results.json"))
for c in od["cases"]:
    c["images"] = {k: v.replace(out + "/run", "/nowhere/results") for k, v in c["images"].items()}
hostile = '<script>alert(1)</script> & "quoted" \x01'
od["cases"][0]["reason"] = hostile  # markup and a control character in a reason,
od["cases"][1]["status"] = "<b>BOGUS</b>"  # and a status texbench does not know
json.dump(od, open(other + "/results.json", "w"))
p = subprocess.run([tb, "report", out + "/run/results.json", other + "/results.json", "--html", out + "/two.html",
                    "--csv", out + "/two.csv", "--junit", out + "/two.xml"], capture_output=True, text=True)
check(p.returncode == 0, "report on two files: exit %d %s" % (p.returncode, p.stderr.strip()))
two = list(csv.DictReader(open(out + "/two.csv", newline="")))
check(len(two) == 2 * len(cases), "two files: %d csv rows" % len(two))
html = open(out + "/two.html").read()
check('<th>unknown</th>' in html, "two files: the summary counts the unknown status")
check("<script>" not in html and "<b>BOGUS" not in html and "&lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;quoted&quot;" in html,
      "two files: markup in a results file is escaped in the HTML")
try:
    unknown = [e.get("type") for e in ET.parse(out + "/two.xml").getroot().iter("error") if "BOGUS" in e.get("type")]
except ET.ParseError as e:
    unknown = [str(e)]
check(unknown == ["<b>BOGUS</b>"], "two files: the JUnit XML parses, the unknown status is an error: %s" % unknown)
heads = html.split('<table class="matrix">')[1].split("</tr>")[0].count("<th>") - 1
check(heads == 4, "two files: the status matrix has a column per device (%d)" % heads)
failing = sum(c["status"] in ("FAIL", "QUALITY_WARNING") for c in cases + od["cases"])
imgs = html.split('<section id="failures">')[1].split("</section>")[0].count('<span class="im ')
check(imgs == failing * 4, "two files: %d images embedded for %d failing cases (4 each)" % (imgs, failing))

# Bad input: a clear message naming the file, exit 2, the other files still reported
open(out + "/notjson.json", "w").write("{ not json")
json.dump({"schema": "something-else/2"}, open(out + "/other.json", "w"))
for bad, words in ((out + "/missing.json", "cannot read"), (out + "/notjson.json", "is not JSON"),
                   (out + "/other.json", "is not a texbench results file")):
    target = out + "/bad.md"
    if os.path.exists(target):
        os.remove(target)
    p = subprocess.run([tb, "report", bad, out + "/run/results.json", "--markdown", target], capture_output=True, text=True)
    check(p.returncode == 2 and bad in p.stderr and words in p.stderr and os.path.exists(target),
          "bad %s: exit %d, '%s', the good file still reported" % (os.path.basename(bad), p.returncode, p.stderr.strip()))
p = subprocess.run([tb, "report", out + "/missing.json", "--html", out + "/none.html"], capture_output=True, text=True)
check(p.returncode == 2 and not os.path.exists(out + "/none.html"), "only bad files: exit %d, nothing written" % p.returncode)
# no output named: report.html beside the results file, and where it went said (issue 21)
p = subprocess.run([tb, "report", out + "/run/results.json"], capture_output=True, text=True)
check(p.returncode == 0 and os.path.exists(out + "/run/report.html") and out + "/run/report.html" in p.stdout,
      "no output named: report.html beside results.json: exit %d, %s" % (p.returncode, p.stdout.strip()))

# A mask with three flagged pixels (one red, two yellow) among 24x16: the report
# rings each where it is, so that they can be found; one of 100 (more than
# TB__MARK_MAX, 64) is not ringed.
import struct, zlib
def png(path, w, h, px):  # px: {(x, y): (r, g, b)} on black, RGBA8
    raw = b"".join(b"\0" + b"".join(bytes(px.get((x, y), (0, 0, 0))) + b"\xff" for x in range(w)) for y in range(h))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    open(path, "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))
                           + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
marks = {(3, 2): (255, 0, 0), (20, 9): (255, 255, 0), (7, 15): (255, 255, 0)}
many = {(x % 24, x // 24): (255, 0, 0) for x in range(100)}
png(out + "/few.mask.png", 24, 16, marks)
png(out + "/many.mask.png", 24, 16, many)
mk = lambda name, mask, n: {"case": name, "technique": "filters", "backend": "gl", "status": "QUALITY_WARNING",
                            "reason": "", "params": {}, "images": {"mask": mask}, "verify": {"warned_pixels": n}}
json.dump({"schema": "texbench-results/1", "backends": [{"name": "gl", "started": True}],
           "cases": [mk("filters.few", out + "/few.mask.png", 3), mk("filters.many", out + "/many.mask.png", 100)]},
          open(out + "/marks.json", "w"))
p = subprocess.run([tb, "report", out + "/marks.json", "--html", out + "/marks.html"], capture_output=True, text=True)
h = open(out + "/marks.html").read() if p.returncode == 0 else ""
rings = re.findall(r'<svg class="marks" viewBox="0 0 24 16"[^>]*>(.*?)</svg>', h)
got = sorted((float(a), float(b)) for a, b in re.findall(r'<circle cx="([0-9.]+)" cy="([0-9.]+)"', rings[0])) if rings else []
t.check(len(rings) == 1 and got == sorted((x + 0.5, y + 0.5) for x, y in marks)
        and "3 flagged pixels ringed" in h and "100 flagged" not in h,
        "three flagged pixels ringed where they are, a hundred not (%s; exit %d %s)" % (got, p.returncode, p.stderr[:200]))
main = open(out + "/report/report.html").read()
t.check(main.count('<td class="verdict s-FAIL">NOT conformant</td>') == 2
        and '<td class="verdict s-PASS">conformant</td>' in h,
        "a verdict per column at the top: the planted failures' gl and vk NOT conformant, warnings alone conformant")
# the list of the cases nearest to failing: the conformant cases with the most
# warned pixels first (the marks' results: 100, then 3); none in the run's
# (its conformant cases passed the strict profile everywhere), said
near = re.findall(r'<tr><td class="mono">(filters\.[a-z]+)</td><td>gl</td><td class="n">([0-9]+)</td>',
                  h.split("Nearest to failing", 1)[-1].split("</table>", 1)[0])
t.check(near == [("filters.many", "100"), ("filters.few", "3")], "nearest to failing: %s" % near)
run_cases = json.load(open(out + "/run/results.json"))["cases"]
none = all(not (c.get("verify") or {}).get("warned_pixels") for c in run_cases if c["status"] in ("PASS", "QUALITY_WARNING"))
t.check(none == ("every conformant case passed the strict profile everywhere" in main),
        "the run's own list: none, and said so, exactly when no conformant case warned a pixel")
# A picture larger than 640 a side (1300x700) is embedded as a reduced copy
# inside a link to the file; the mask beside it stays full size.
import base64
big = {(x, y): (x % 256, y % 256, (x * y) % 256) for x in range(1300) for y in range(0, 700, 7)}
png(out + "/big.rendered.png", 1300, 700, big)
png(out + "/big.mask.png", 1300, 700, {(5, 5): (255, 0, 0)})
json.dump({"schema": "texbench-results/1", "backends": [{"name": "gl", "started": True}],
           "cases": [{"case": "filters.big", "technique": "filters", "backend": "gl", "status": "QUALITY_WARNING",
                      "reason": "", "params": {}, "verify": {"warned_pixels": 1},
                      "images": {"rendered": out + "/big.rendered.png", "mask": out + "/big.mask.png"}}]},
          open(out + "/big.json", "w"))
p = subprocess.run([tb, "report", out + "/big.json", "--html", out + "/big.html"], capture_output=True, text=True)
h = open(out + "/big.html").read() if p.returncode == 0 else ""
sizes = []
for data in re.findall(r"base64,([A-Za-z0-9+/=]+)\)", h):
    d = base64.b64decode(data)
    sizes.append(struct.unpack(">II", d[16:24]))
t.check(('<a class="full" href="%s/big.rendered.png"' % out) in h and (640, 345) in sizes and (1300, 700) in sizes
        and not [f for f in os.listdir(out) if ".small-" in f],
        "a 1300x700 rendering embedded at 640x345 inside a link to the file, its mask at full size, no copy left "
        "(%s; exit %d %s)" % (sizes, p.returncode, p.stderr[:200]))
t.finish("report")
PY

#!/bin/sh
# compare.sh TEXBENCH OUTDIR - `texbench compare BASE NEW` on one short
# real run (two filters cases on gl) with seeded samples in place of the
# measured ones, and copies of it with planted changes (written here with
# Python, so no verdict depends on this machine's timing): identical runs regress nothing (exit 0); PASS to FAIL and a
# CRASH are regressions listed worst first (exit 1); samples scaled by 1.2
# are slower, by 1.01 not; an unstable case is unknown; a FLIP rise beyond
# the threshold is worse quality; warned pixels grown beyond max(10 x BASE,
# BASE + 16) are a regression (146 -> 1470, 0 -> 17), a slight growth or
# one under the floor not (146 -> 160, 146 -> 1460, 0 -> 3); a case in one run only and a different
# LP_NUM_THREADS are said; --json and --junit parse; a missing file,
# truncated JSON, another schema version and a case without samples are
# exit 2 naming the file.
set -u
tb=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
# TB_BUSY_SHARE=1.01: the planted "stable": false stays "unstable", not a busy machine's, while ctest
# runs other tests beside this one (bench/run/busy.h)
TB_BUSY_SHARE=1.01 "$tb" run --backend gl --time-cap 0.2 --quiet --out "$out/run" \
	filters:min=linear:mag=linear filters:view=closeup:min=linear:mag=linear >"$out/run.log" 2>&1
python3 - "$tb" "$out" "$(dirname "$0")" <<'PY'
import copy, json, random, subprocess, sys
import xml.etree.ElementTree as ET
tb, out = sys.argv[1], sys.argv[2]
sys.path.insert(0, sys.argv[3])
from results import Checks, load, skip, started
t = Checks()

run = load(out, "run")
if "gl" not in started(run) or len(run["cases"]) != 2 or any(not c.get("frame_ms") for c in run["cases"]):
    skip("gl did not start or time its two cases")
# the base: both cases PASS and stable with 80 samples spread 1% (seeded),
# whatever this machine measured
base = copy.deepcopy(run)
rng = random.Random(12)
for c in base["cases"]:
    c["status"], c["stable"], c["stable_reason"] = "PASS", True, None
    c["frame_ms"]["samples"] = [0.3 * rng.gauss(1, 0.01) for _ in range(80)]
    c["frame_ms"]["median"] = sorted(c["frame_ms"]["samples"])[40]

def write(name, doc):
    path = "%s/%s.json" % (out, name)
    with open(path, "w") as f:
        json.dump(doc, f)
    return path

def variant(name, change):
    doc = copy.deepcopy(base)
    change(doc)
    return write(name, doc)

def compare(a, b, *args):
    return subprocess.run([tb, "compare", a, b] + list(args), capture_output=True, text=True)

def scale(k):
    def change(doc):
        c = doc["cases"][0]
        c["frame_ms"]["samples"] = [x * k for x in c["frame_ms"]["samples"]]
        c["frame_ms"]["median"] *= k
    return change

base_path = write("base", base)
floor, closeup = base["cases"][0]["case"], base["cases"][1]["case"]

# identical runs: nothing regressed, both cases "same"
p = compare(base_path, write("same", base), "--json", out + "/same.compare.json")
d = json.load(open(out + "/same.compare.json")) if p.returncode == 0 else None
t.check(p.returncode == 0 and "nothing regressed" in p.stdout and d and not d["regressed"]
        and [c["time"]["verdict"] for c in d["cases"]] == ["same", "same"],
        "identical runs: exit 0, nothing regressed, both same (exit %d)" % p.returncode)
t.check("environment: no differences" in p.stdout, "identical runs: no environment difference")

# a folder is read as its results.json
p = compare(out + "/run", out + "/run")
t.check(p.returncode in (0, 1) and "2 cases compared" in p.stdout, "a folder stands for its results.json (exit %d)"
        % p.returncode)

# PASS -> FAIL and PASS -> CRASH: exit 1, the CRASH listed first, then the FAIL
def statuses(doc):
    doc["cases"][0]["status"], doc["cases"][0]["reason"] = "FAIL", "12 of 65536 pixels fail"
    doc["cases"][1]["status"], doc["cases"][1]["reason"], doc["cases"][1]["frame_ms"] = "CRASH", "signal 11", None
p = compare(base_path, variant("statuses", statuses), "--json", out + "/statuses.compare.json",
            "--junit", out + "/statuses.junit.xml")
lines = p.stdout.splitlines()
conf = lines[lines.index("conformance changes (worst first):") + 1:] if "conformance changes (worst first):" in lines else []
t.check(p.returncode == 1, "PASS -> FAIL: exit 1 (%d)" % p.returncode)
t.check(len(conf) >= 2 and conf[0].split()[0] == "regression" and closeup in conf[0] and "PASS -> CRASH" in conf[0]
        and floor in conf[1] and "PASS -> FAIL" in conf[1],
        "the regressions worst first: CRASH, then FAIL (%s)" % conf[:2])
d = json.load(open(out + "/statuses.compare.json"))
byname = {c["case"]: c for c in d["cases"]}
t.check(d["schema"] == "texbench-compare/1" and d["regressed"] and d["summary"]["status_regressions"] == 2
        and byname[floor]["status_change"] == "regression" and byname[closeup]["time"] is None,
        "--json: two status regressions, the crashed case not timed")
x = ET.parse(out + "/statuses.junit.xml").getroot()
suite = x.find("testsuite")
fails = [tc.get("name") for tc in suite.iter("testcase") if tc.find("failure") is not None]
t.check(suite.get("tests") == "2" and suite.get("failures") == "2" and sorted(fails) == sorted([floor, closeup]),
        "--junit parses: two testcases, two failures (%s)" % fails)

# FAIL -> PASS is a fix, not a regression
fixed = copy.deepcopy(base)
fixed["cases"][0]["status"] = "FAIL"
p = compare(write("failing", fixed), base_path)
t.check(p.returncode == 0 and any(l.split()[:1] == ["fix"] and floor in l for l in p.stdout.splitlines()),
        "FAIL -> PASS: a fix, exit 0 (%d)" % p.returncode)

# samples scaled by 1.2: slower, exit 1; by 1.01: not slower
p = compare(base_path, variant("slow120", scale(1.2)), "--json", out + "/slow120.compare.json")
d = json.load(open(out + "/slow120.compare.json"))
c = {c["case"]: c for c in d["cases"]}[floor]
t.check(p.returncode == 1 and c["time"]["verdict"] == "slower" and abs(c["time"]["ratio"] - 1.2) < 1e-9
        and c["time"]["ci95"][0] > 1.03 and c["time"]["p_holm"] < 0.05,
        "samples x1.2: slower, ratio 1.2, interval above 1.03, corrected p < 0.05 (exit %d, %s)"
        % (p.returncode, c["time"]))
t.check({c["case"]: c for c in d["cases"]}[closeup]["time"]["verdict"] == "same", "the untouched case stays same")
t.check(any(l.split()[:1] == ["slower"] and floor in l for l in p.stdout.splitlines()), "the table says slower")
p = compare(variant("slow120", scale(1.2)), base_path, "--json", out + "/fast.compare.json")
d = json.load(open(out + "/fast.compare.json"))
t.check(p.returncode == 0 and d["summary"]["faster"] == 1, "the other way round: faster, exit 0 (%d)" % p.returncode)
p = compare(base_path, variant("slow101", scale(1.01)), "--json", out + "/slow101.compare.json")
d = json.load(open(out + "/slow101.compare.json"))
v = {c["case"]: c for c in d["cases"]}[floor]["time"]["verdict"]
t.check(p.returncode == 0 and v in ("same", "unknown"), "samples x1.01: not slower (%s, exit %d)" % (v, p.returncode))
p = compare(base_path, variant("slow101", scale(1.01)), "--threshold", "0.5%", "--json", out + "/t05.compare.json")
d = json.load(open(out + "/t05.compare.json"))
v = {c["case"]: c for c in d["cases"]}[floor]["time"]
t.check(d["threshold"] == 0.005 and (v["verdict"] == "slower") == (v["ci95"][0] > 1.005 and v["p_holm"] <= 0.05),
        "--threshold 0.5%%: x1.01 slower exactly when the interval clears 1.005 (%s)" % v)

# an unstable case: unknown, never a verdict, even when much slower
def unstable(doc):
    scale(1.2)(doc)
    doc["cases"][0]["stable"], doc["cases"][0]["stable_reason"] = False, "trials 1 and 2 disagree"
p = compare(base_path, variant("unstable", unstable), "--json", out + "/unstable.compare.json")
d = json.load(open(out + "/unstable.compare.json"))
c = {c["case"]: c for c in d["cases"]}[floor]["time"]
t.check(p.returncode == 0 and c["verdict"] == "unknown" and "unstable in NEW" in c["why"]
        and "run more" in p.stdout, "unstable: unknown, run more (exit %d, %s)" % (p.returncode, c))

# too few samples: unknown
def few(doc):
    doc["cases"][0]["frame_ms"]["samples"] = doc["cases"][0]["frame_ms"]["samples"][:5]
p = compare(base_path, variant("few", few), "--json", out + "/few.compare.json")
d = json.load(open(out + "/few.compare.json"))
c = {c["case"]: c for c in d["cases"]}[floor]["time"]
t.check(p.returncode == 0 and c["verdict"] == "unknown" and "too few samples" in c["why"],
        "5 samples: unknown, too few (%s)" % c["why"])

# FLIP up by 0.05: worse quality, exit 1; by 0.005: nothing
def flip(k):
    def change(doc):
        doc["cases"][1]["quality"]["flip_mean"] += k
    return change
p = compare(base_path, variant("flip", flip(0.05)))
t.check(p.returncode == 1 and any(l.split()[:1] == ["worse"] and closeup in l for l in p.stdout.splitlines()),
        "FLIP +0.05: worse quality, exit 1 (%d)" % p.returncode)
p = compare(base_path, variant("flip_small", flip(0.005)))
t.check(p.returncode == 0, "FLIP +0.005: within the default 0.01 (exit %d)" % p.returncode)
p = compare(base_path, variant("flip_small", flip(0.005)), "--flip-threshold", "0.001")
t.check(p.returncode == 1, "FLIP +0.005 with --flip-threshold 0.001: worse (exit %d)" % p.returncode)

# warned pixels (verify.warned_pixels): NEW beyond max(10 x BASE, BASE + 16)
# is a regression whatever the statuses (QUALITY_WARNING fails no run)
def warned(n, status="QUALITY_WARNING"):
    def change(doc):
        c = doc["cases"][0]
        c["status"], c["verify"]["warned_pixels"] = status, n
        c["reason"] = "0 of 65536 pixels fail the relaxed profile, %d pass only it" % n if n else ""
    return change
wbase = variant("warned_base", warned(146))
p = compare(wbase, variant("warned_10x", warned(1470)), "--json", out + "/warned.compare.json", "--junit",
            out + "/warned.compare.xml")
d = json.load(open(out + "/warned.compare.json")) if p.returncode in (0, 1) else None
w = d and {c["case"]: c for c in d["cases"]}[floor]["warned_pixels"]
t.check(p.returncode == 1 and "REGRESSED" in p.stdout and any(
        l.split()[:2] == ["regression", "gl"] and floor in l and "146 -> 1470 (more than 1460)" in l
        for l in p.stdout.splitlines()), "warned pixels 146 -> 1470 (tenfold and more): a regression, exit 1 (%d)"
        % p.returncode)
t.check(d and d["regressed"] and d["summary"]["warned_regressions"] == 1 and d["summary"]["status_regressions"] == 0
        and w == {"base": 146, "new": 1470, "limit": 1460, "verdict": "regression"},
        "--json: the warned-pixel regression with both counts and the limit (%s)" % w)
j = ET.parse(out + "/warned.compare.xml").getroot().find("testsuite")
t.check(j.get("failures") == "1" and any("warned pixels 146 -> 1470" in (f.get("message") or "")
                                         for f in j.iter("failure")), "--junit: a failure naming the warned pixels")
p = compare(wbase, variant("warned_limit", warned(1460)))
t.check(p.returncode == 0 and "nothing regressed" in p.stdout, "146 -> 1460 (the limit itself): not a regression "
        "(exit %d)" % p.returncode)
p = compare(wbase, variant("warned_slight", warned(160)), "--json", out + "/warned_slight.compare.json")
d = json.load(open(out + "/warned_slight.compare.json")) if p.returncode in (0, 1) else None
t.check(p.returncode == 0 and d and {c["case"]: c for c in d["cases"]}[floor]["warned_pixels"]["verdict"] == "within",
        "146 -> 160 (a slight growth): within, exit 0 (%d)" % p.returncode)
pass0 = variant("warned_pass", warned(0, "PASS"))
p = compare(pass0, variant("warned_3", warned(3)))
t.check(p.returncode == 0 and "changed" in p.stdout, "PASS 0 -> QUALITY_WARNING 3 (under the floor of 16): a "
        "change only, exit 0 (%d)" % p.returncode)
p = compare(pass0, variant("warned_17", warned(17)))
t.check(p.returncode == 1 and "0 -> 17 (more than 16)" in p.stdout, "PASS 0 -> QUALITY_WARNING 17: beyond the "
        "floor, a regression (exit %d)" % p.returncode)

# a case in one run only and a different environment: said first
def env(doc):
    doc["cases"].pop(1)
    doc["environment"]["LP_NUM_THREADS"] = "1"
    doc["environment"]["size"]["width"] = 263
    doc["suite"] = {"name": "full", "case_count": 816, "hash": "0123456789abcdef"}
p = compare(base_path, variant("env", env))
lines = p.stdout.splitlines()
envl = [i for i, l in enumerate(lines) if "LP_NUM_THREADS" in l or l.split()[:1] in (["suite"], ["size"])]
conf = [i for i, l in enumerate(lines) if l.startswith("conformance")]
t.check(p.returncode == 0 and len(envl) == 3 and conf and envl[-1] < conf[0] and "case set" in p.stdout
        and "full of 816 cases" in p.stdout and "263x256" in p.stdout,
        "LP_NUM_THREADS, size, suite and the case set differ: said before the conformance (exit %d)" % p.returncode)
t.check(any(l.split()[:2] == ["only", "BASE"] and closeup in l for l in lines), "the missing case is listed")
# a pinned run (taskset) against a free-running one: the CPUs each could use, said
def pinned(doc):
    doc["environment"]["cpus_allowed"] = "1"
p = compare(base_path, variant("pinned", pinned))
t.check(base["environment"].get("cpus_allowed") not in (None, "", "1") and
        any(l.split()[:1] == ["cpus_allowed"] and l.rstrip().endswith("-> 1") for l in p.stdout.splitlines()),
        "a run recorded its CPUs (%s); a pinned one's are said as a difference" % base["environment"].get("cpus_allowed"))

# results that cannot be read: exit 2 naming the file and what was expected
text = open(base_path).read()
with open(out + "/truncated.json", "w") as f:
    f.write(text[: len(text) // 2])
other = copy.deepcopy(base)
other["schema"] = "texbench-results/999"
nosamples = copy.deepcopy(base)
del nosamples["cases"][0]["frame_ms"]["samples"]
for path, needle in ((out + "/missing.json", "cannot read"), (out + "/truncated.json", "not JSON"),
                     (write("schema999", other), "texbench-results/999"),
                     (write("nosamples", nosamples), "no frame_ms.samples")):
    name = path.split("/")[-1]
    # each as NEW; another schema version as BASE too
    for args in ((base_path, path),) + (((path, base_path),) if "999" in name else ()):
        p = compare(*args)
        t.check(p.returncode == 2 and needle in p.stderr and name in p.stderr and p.stdout == "",
                "%s as %s: exit 2, '%s' (%s)" % (name, "NEW" if args[1] == path else "BASE", needle,
                                                p.stderr.strip()[:160]))

# usage errors
for args, needle in (([base_path], "expected two results"), ([base_path, base_path, base_path], "third"),
                     ([base_path, base_path, "--threshold", "lots"], "--threshold"),
                     ([base_path, base_path, "--flip-threshold"], "needs a value"),
                     ([base_path, base_path, "--bogus"], "unknown option")):
    p = subprocess.run([tb, "compare"] + args, capture_output=True, text=True)
    t.check(p.returncode == 2 and needle in p.stderr, "usage %s: exit 2 (%s)" % (args[2:] or len(args),
                                                                                p.stderr.strip()[:120]))
t.finish("compare")
PY

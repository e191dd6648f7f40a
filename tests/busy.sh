#!/bin/sh
# busy.sh TEXBENCH OUTDIR - a busy machine is said, not measured (issue 21,
# section 5; bench/run/busy.h): one short case on the null backend timed
# while two busy loops of this test hold both cores is "stable": false
# with the reason "the machine was busy: other processes used N% of the
# C cores ... (threshold 25%)", timing.machine says so, the end of the run
# says so, compare calls it unknown, the report marks it; TB_BUSY_SHARE
# above 1 turns the rule off; ab leaves a busy round out of a side's pool
# while the side has another and says unknown when it has none. Then the
# same case on the idle machine is not busy. Runs alone (RUN_SERIAL): the
# idle half waits for a quiet second first and tries again when other work
# (another build on this machine) shares it; when the machine never is
# idle, that half is skipped (exit 77) after the others passed.
set -u
tb=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
. "$(dirname "$0")/lib.sh"
unset TB_BUSY_SHARE
case_=selftest:behaviour=pass
run() { # run NAME [NAME=VALUE...]: the case on null, 0.5 s of timing, in that environment
	name=$1
	shift
	env "$@" "$tb" run --backend null --no-quality --time-cap 0.5 --out "$out/$name" "$case_" >"$out/$name.log" 2>&1
}

loops=""
stop_loops() {
	for p in $loops; do kill "$p" 2>/dev/null; done
	for p in $loops; do wait "$p" 2>/dev/null; done
	loops=""
}
trap stop_loops EXIT
trap 'stop_loops; exit 130' INT TERM
start_loops() { # one loop per core this test may run on
	n=$(python3 -c "import os; print(len(os.sched_getaffinity(0)))")
	i=0
	while [ "$i" -lt "$n" ]; do
		sh -c 'while :; do :; done' &
		loops="$loops $!"
		i=$((i + 1))
	done
	sleep 0.3 # the loops running before the case starts
}

# --- busy: loops on every core --------------------------------------------------------
start_loops
run busy
run busy_off TB_BUSY_SHARE=1.01
stop_loops
check "busy loops on every core: \"stable\": false, the reason says the machine was busy, by how much" json \
	"$out/busy/results.json" "cs[0]['stable'] is False and cs[0]['stable_reason'].startswith('the machine was busy: \
other processes used ') and '%% of the %d core' % cs[0]['timing']['machine']['cores'] in cs[0]['stable_reason'] \
	 and '(threshold 25%' in cs[0]['stable_reason']"
python3 - "$out/busy/results.json" <<'PY' || fails=$((fails + 1))
import json, sys
m = json.load(open(sys.argv[1]))["cases"][0]["timing"]["machine"]
print("    busy loops: others used %.0f%% of %d cores (threshold %.0f%%), load average %s, steal %.0f%%, over %.0f ms"
      % (100 * m["others_cpu_share"], m["cores"], 100 * m["threshold"], m["loadavg"], 100 * m["steal_share"], m["ms"]))
ok = m["busy"] is True and m["others_cpu_share"] > 0.5 and m["threshold"] == 0.25 and m["cores"] >= 1 \
    and m["loadavg"] >= 0 and 0 <= m["steal_share"] <= 1 and m["ms"] > 0
print(("ok   " if ok else "FAIL ") + "timing.machine: others' share above half the cores, busy, the cores, the load average")
sys.exit(0 if ok else 1)
PY
check "the end of the run says how many cases were timed on a busy machine" \
	grep -q "^texbench: 1 of 1 timed cases were timed on a busy machine (other processes used up to " "$out/busy.log"
check "TB_BUSY_SHARE=1.01 turns the rule off: not busy, no busy reason" json "$out/busy_off/results.json" \
	"cs[0]['timing']['machine']['busy'] is False and cs[0]['timing']['machine']['threshold'] == 1.01 \
	 and 'busy' not in (cs[0]['stable_reason'] or '')"

# compare: a busy NEW is unknown, with the reason
"$tb" compare "$out/busy_off" "$out/busy" --json "$out/compare.json" >"$out/compare.log" 2>&1
check "compare against a busy run: unknown, run more on an idle machine, the reason" json "$out/compare.json" \
	"c[0]['time']['verdict'] == 'unknown' and 'NEW was timed on a busy machine (the machine was busy' in c[0]['time']['why'] \
	 and c[0]['time']['new_busy_rounds'] == 1 and c[0]['time']['base_busy_rounds'] == 0"
check "compare prints it" grep -q "unknown .*run more, on an idle machine: NEW was timed on a busy machine" "$out/compare.log"

# the report: a banner and a note beside the case's frame times
"$tb" report "$out/busy/results.json" --html "$out/busy.html" >/dev/null 2>&1
check "the report says it: a banner and the case marked" sh -c 'grep -q "<p class=\"busy\"><b>A busy machine:</b> 1 of 1 timed" "$1" &&
	grep -q "<span class=\"busy\" title=\"the machine was busy: .*\">busy machine: others used [0-9]*% of the cores" "$1"' \
	sh "$out/busy.html"

# ab: rounds marked busy by a wrapper (B's round 1, or every round of B)
wrap=$out/busy-b
cat >"$wrap" <<EOF
#!/usr/bin/env python3
import json, os, subprocess, sys
rc = subprocess.run(["$tb"] + sys.argv[1:]).returncode
folder = sys.argv[sys.argv.index("--out") + 1]
path = folder + "/results.json"
if os.environ["TB_BUSY_ROUNDS"] == "all" or folder.endswith("/1"):
    d = json.load(open(path))
    for c in d["cases"]:
        c["stable"], c["stable_reason"] = False, "the machine was busy: planted"
        c["timing"]["machine"] = dict(c["timing"]["machine"] or {}, busy=True, others_cpu_share=0.9)
    json.dump(d, open(path, "w"))
sys.exit(rc)
EOF
chmod +x "$wrap"
for rounds in one all; do # two rounds, B's first busy; one round, busy
	TB_BUSY_SHARE=1.01 "$tb" ab --rounds "$([ $rounds = one ] && echo 2 || echo 1)" --out "$out/ab_$rounds" \
		--b-bin "$wrap" --b "TB_BUSY_ROUNDS=$rounds" --backend null --no-quality --time-cap 0.2 "$case_" \
		>"$out/ab_$rounds.log" 2>&1
done
check "ab, B's round 1 busy: left out of B's pool (said), the verdict from round 2" json "$out/ab_one/compare.json" \
	"(t := c[0]['time'])['new_busy_rounds'] == 1 and t['new_rounds'] == 2 and t['base_busy_rounds'] == 0 \
	 and t['new_samples'] == len(json.load(open('$out/ab_one/b/2/results.json'))['cases'][0]['frame_ms']['samples']) \
	 and 'busy machine' not in t['why']"
check "ab says which round of which side was busy" grep -q "^ab: round 1: B timed 1 of 1 cases on a busy machine" \
	"$out/ab_one.log"
check "ab, B's only round busy: unknown, run more on an idle machine, its times still shown" json \
	"$out/ab_all/compare.json" "(t := c[0]['time'])['verdict'] == 'unknown' and t['why'] == 'run more, on an idle \
machine: B was timed on a busy machine (the machine was busy: planted)' and t['new_samples'] > 0 and t['new_rounds'] == 1"

# --- idle: the same case, no loops -------------------------------------------------------
# others' share of the whole machine over one second, nothing of this test running
quiet() {
	python3 - <<'PY'
import time
def ticks():
    f = open("/proc/stat").readline().split()[1:9]
    v = [int(x) for x in f]
    return sum(v) - v[3] - v[4], sum(v)
b0, t0 = ticks(); time.sleep(1); b1, t1 = ticks()
share = (b1 - b0) / max(t1 - t0, 1)
print("    the machine before the idle run: %.0f%% busy" % (100 * share))
raise SystemExit(0 if share < 0.08 else 1)
PY
}
idle=none
for try in 1 2 3 4 5 6; do
	quiet || { sleep 1; continue; }
	run idle
	if json "$out/idle/results.json" "cs[0]['timing']['machine']['busy'] is False" 2>/dev/null; then
		idle=yes
		break
	fi
	if quiet; then idle=no; fi # quiet before and after, and still busy: the rule is wrong
	python3 -c "import json; print('    try %s:' % '$try', json.load(open('$out/idle/results.json'))['cases'][0]['timing']['machine'])"
done
if [ "$idle" = yes ]; then
	python3 -c "import json; m = json.load(open('$out/idle/results.json'))['cases'][0]['timing']['machine']; \
print('    idle: others used %.1f%% of %d cores' % (100 * m['others_cpu_share'], m['cores']))"
	check "on the idle machine: not busy, no busy reason, not said at the end" json "$out/idle/results.json" \
		"cs[0]['timing']['machine']['busy'] is False and cs[0]['timing']['machine']['others_cpu_share'] < 0.25 \
		 and 'busy' not in (cs[0]['stable_reason'] or '')"
	check "the end of the idle run says nothing of a busy machine" sh -c '! grep -q "busy machine" "$1"' sh "$out/idle.log"
elif [ "$idle" = no ]; then
	check "on the idle machine (quiet before and after the run): not busy" false
else
	echo "skip: the machine was never idle (other work shares it): the idle half not run"
	[ "$fails" -eq 0 ] && { echo "$fails failed"; exit 77; }
fi
finish

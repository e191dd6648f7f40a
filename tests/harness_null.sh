#!/bin/sh
# harness_null.sh TEXBENCH OUTDIR - the harness on the null backend:
# statuses, exit codes, crash and timeout isolation, results files, images,
# frame counts, a backend that cannot start, the progress line.
set -u
tb=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
. "$(dirname "$0")/lib.sh"

"$tb" run --backend null selftest:behaviour=pass --out "$out/pass" --quiet >/dev/null 2>&1
check "a passing case exits 0" test $? -eq 0
check "results.json schema and fields" json "$out/pass/results.json" \
	"d['schema']=='texbench-results/1' and d['environment']['cores']>=1 and 'LP_NUM_THREADS' in d['environment'] \
	 and d['texbench']['version'] and d['backends'][0]['name']=='null' and d['backends'][0]['caps']['api']=='null' \
	 and all(k in d['cases'][0] for k in ['case','technique','backend','params','status','reason','frame_ms','gpu_ms','verify','images']) \
	 and d['cases'][0]['status']=='PASS' and d['cases'][0]['params']=={'behaviour':'pass','ms':'1'}"
check "frame statistics are complete" json "$out/pass/results.json" \
	"all(k in d['cases'][0]['frame_ms'] for k in ['median','p5','p95','p99','mean','sd','mad','cv','n','ci95']) \
	 and d['cases'][0]['frame_ms']['ci95'][0] <= d['cases'][0]['frame_ms']['median'] <= d['cases'][0]['frame_ms']['ci95'][1] \
	 and d['cases'][0]['gpu_ms'] is None and d['cases'][0]['verify']['total_pixels']==256*256"
check "memory: selftest makes no device object of its own" json "$out/pass/results.json" \
	"cs[0]['memory_bytes']==0 and cs[0]['memory']=={'textures':0,'targets':0,'buffers':0}"
"$tb" run --backend null selftest:behaviour=images --out "$out/memory" --quiet >/dev/null 2>&1
check "memory: its second 16x16 target, colour and depth, counted (the harness's own target not)" \
	json "$out/memory/results.json" "cs[0]['memory_bytes']==16*16*8 and cs[0]['memory']['targets']==16*16*8"

"$tb" run --backend null selftest:behaviour=fail --out "$out/fail" --quiet >/dev/null 2>&1
check "a failing case exits 1" test $? -eq 1
check "FAIL counts every pixel and keeps five images" json "$out/fail/results.json" \
	"d['cases'][0]['status']=='FAIL' and d['cases'][0]['verify']['failed_pixels']==65536 \
	 and sorted(d['cases'][0]['images'])==['flip','ideal','mask','reference','rendered']"
check "the images exist" test -s "$out/fail/images/null/selftest.fail.mask.png" -a \
	-s "$out/fail/images/null/selftest.fail.rendered.png" -a -s "$out/fail/images/null/selftest.fail.reference.png"

"$tb" run --backend null selftest:behaviour=crash selftest:behaviour=pass --out "$out/crash" --quiet >/dev/null 2>&1
check "a crash exits 1" test $? -eq 1
check "the crash is CRASH and the next case still runs" jsonl "$out/crash/results.jsonl" \
	"[r['status'] for r in rows]==['CRASH','PASS'] and 'signal 11' in rows[0]['reason']"
# Where it died: the signal and a backtrace in the results, the innermost
# frames outside libc's raise/abort path in the reason; with binutils'
# addr2line, texbench's own static functions by name and line.
"$tb" run --backend null selftest:behaviour=abort selftest:behaviour=crash --out "$out/where" --quiet >/dev/null 2>&1
check "a crash's backtrace is in its results" jsonl "$out/where/results.jsonl" \
	"[r['crash']['signal'] for r in rows]==[6,11] and all(any('tb_run_case' in f for f in r['crash']['backtrace']) \
	 for r in rows) and all('(crash.backtrace has every frame)' in r['reason'] for r in rows)"
check "the reason names frames beyond raise and abort" jsonl "$out/where/results.jsonl" \
	"all(' in ' in r['reason'] and not any(w in r['reason'].split(' in ', 1)[1].split(' < ')[0] for w in \
	 ('raise', 'abort', 'gsignal', 'libc.so')) for r in rows) and 'signal 6 (Aborted)' in rows[0]['reason']"
if command -v addr2line >/dev/null 2>&1; then
	check "addr2line names the planted crash's function and line" jsonl "$out/where/results.jsonl" \
		"all(' in draw < ' in r['reason'] and any(' draw at selftest.c:' in f for f in r['crash']['backtrace']) \
		 for r in rows)"
fi
check "a case that does not crash has no crash report" jsonl "$out/crash/results.jsonl" "'crash' not in rows[1]"
"$tb" report "$out/where/results.json" --html "$out/where/report.html" >/dev/null 2>&1
check "the HTML report lists the crashes with their backtraces" python3 -c "
import sys
h = open(sys.argv[1]).read().split('id=\"failures\"')[1]
sys.exit(0 if h.count('<details><summary>backtrace where it died (signal ') == 2 and 'tb_run_case' in h and 'CRASH</span> selftest.abort' in h
         else 1)" "$out/where/report.html"

"$tb" run --backend null selftest:behaviour=hang selftest:behaviour=pass --timeout 1 --frames 2 --warmup 1 \
	--out "$out/hang" --quiet >/dev/null 2>&1
check "a hang exits 1" test $? -eq 1
check "the hang is TIMEOUT and the next case still runs" jsonl "$out/hang/results.jsonl" \
	"[r['status'] for r in rows]==['TIMEOUT','PASS']"
check "the hang says where it was (the child's backtrace when stopped)" jsonl "$out/hang/results.jsonl" \
	"'; it was in ' in rows[0]['reason'] and ' draw < ' in rows[0]['reason'] + ' < ' and rows[0]['hang']['signal']==3 \
	 and any('tb_run_case' in f for f in rows[0]['hang']['backtrace']) and 'hang' not in rows[1]"

"$tb" run --backend null selftest:behaviour=error selftest:behaviour=unsupported --out "$out/err" --quiet >/dev/null 2>&1
check "an INTERNAL_ERROR fails the run (exit 1)" test $? -eq 1
check "a harness error is INTERNAL_ERROR, never FAIL" jsonl "$out/err/results.jsonl" \
	"[r['status'] for r in rows]==['INTERNAL_ERROR','NOT_SUPPORTED'] and 'planted' in rows[0]['reason']"
# A draw that fails inside its frame (a pass open) leaves the device able to
# take the next case of that backend: the frame is abandoned, not kept open.
"$tb" run --backend null selftest:behaviour=draw_error selftest:behaviour=pass --out "$out/drawerr" --quiet \
	>/dev/null 2>&1
check "a draw failing mid-frame is INTERNAL_ERROR and the next case passes" jsonl "$out/drawerr/results.jsonl" \
	"[r['status'] for r in rows]==['INTERNAL_ERROR','PASS'] and 'inside its pass' in rows[0]['reason']"
"$tb" run --backend null selftest:behaviour=unsupported --out "$out/unsup" --quiet >/dev/null 2>&1
check "NOT_SUPPORTED alone is not a failure (exit 0)" test $? -eq 0

# A technique's validate outranks a passing image by the one status table:
# an error there must never leave the case PASS.
"$tb" run --backend null selftest:behaviour=validate_error selftest:behaviour=validate_fail \
	selftest:behaviour=validate_warning --out "$out/validate" --quiet >/dev/null 2>&1
check "validate's verdict ranks over the image's" jsonl "$out/validate/results.jsonl" \
	"[r['status'] for r in rows]==['INTERNAL_ERROR','FAIL','QUALITY_WARNING'] \
	 and all('planted' in r['reason'] for r in rows)"

# Frames are numbered as drawn and the reference is asked for the last one:
# an animated case passes; one whose reference ignores the frame fails.
"$tb" run --backend null selftest:behaviour=animate selftest:behaviour=animate_stale --frames 3 --warmup 2 \
	--out "$out/animate" --quiet >/dev/null 2>&1
check "draw and reference see the same frame" jsonl "$out/animate/results.jsonl" \
	"[r['status'] for r in rows]==['PASS','FAIL']"

# A case's other images (technique.image) are verified, counted and kept
# under their own names.
"$tb" run --backend null selftest:behaviour=images selftest:behaviour=images_fail --frames 2 --warmup 1 \
	--out "$out/images" --quiet >/dev/null 2>&1
check "a second image is verified and counted" jsonl "$out/images/results.jsonl" \
	"[r['status'] for r in rows]==['PASS','FAIL'] and rows[0]['verify']['total_pixels']==256*256+16*16 \
	 and rows[1]['verify']['failed_pixels']==16*16 and 'image second0' in rows[1]['reason'] \
	 and rows[1]['metrics']['images'][0]['status']=='FAIL'"
check "the failing image is kept under its name" test -s "$out/images/images/null/selftest.images_fail.second0.mask.png"

# Per-pass GPU time where the device times passes (Vulkan's timestamps):
# the images case draws two passes a frame; gl's timer is not trusted here.
"$tb" run --backend vk,gl selftest:behaviour=images --frames 4 --warmup 1 --trials 1 --out "$out/passes" --quiet \
	>/dev/null 2>&1
check "each pass's GPU time where timestamps are trusted, none elsewhere" json "$out/passes/results.json" \
	"all((c['status']=='NOT_SUPPORTED') or \
	     (c['backend']=='vk' and len(c['gpu_pass_ms'])==2 and all(p['n']==4 for p in c['gpu_pass_ms']) \
	      and sum(p['p5'] for p in c['gpu_pass_ms']) <= c['gpu_ms']['p99'] + 1e-6) or \
	     (c['backend']=='gl' and c['gpu_pass_ms'] is None) for c in d['cases'])"

# Throughput beside latency (--pipelined N): gl and vk submit N frames
# before one finish; null waits for every frame and says so.
"$tb" run --backend gl,vk,null selftest:behaviour=pass --pipelined 4 --frames 5 --warmup 2 --trials 1 \
	--out "$out/pipelined" --quiet >/dev/null 2>&1
check "--pipelined N: throughput where the backend pipelines, a note where it does not" json \
	"$out/pipelined/results.json" \
	"[c['backend'] for c in cs]==['gl','vk','null'] and all(c['throughput']['frames_in_flight']==4 for c in cs) \
	 and all(c['throughput']['frame_ms']['n']==5 and c['throughput']['ratio_to_latency'] > 0 \
	         and c['throughput']['note'] and c['status']=='PASS' for c in cs[:2]) \
	 and cs[2]['throughput']['frame_ms'] is None and 'waits for every frame' in cs[2]['throughput']['note']"

"$tb" run --backend null selftest:behaviour=pass --frames 7 --warmup 2 --trials 1 --out "$out/frames" --quiet >/dev/null 2>&1
check "--frames N times exactly N frames (one trial)" json "$out/frames/results.json" "d['cases'][0]['frame_ms']['n']==7 \
	 and d['cases'][0]['timing']['batch']==1 and len(d['cases'][0]['timing']['trials'])==1"
"$tb" run --backend null selftest:behaviour=pass --frames 5 --warmup 2 --trials 4 --batch 3 --out "$out/trials" --quiet \
	>/dev/null 2>&1
check "--trials N: N windows of --frames samples of --batch frames, each recorded" json "$out/trials/results.json" \
	"cs[0]['frame_ms']['n']==20 and cs[0]['timing']['batch']==3 and [t['n'] for t in cs[0]['timing']['trials']]==[5]*4 \
	 and cs[0]['stable'] in (True, False) and (cs[0]['stable'] or cs[0]['stable_reason']) and cs[0]['timing']['spread'] >= 0"
check "by default: 3 trials, a batch making a sample of about 1 ms, a stability flag" json "$out/pass/results.json" \
	"len(d['cases'][0]['timing']['trials'])==3 and d['cases'][0]['timing']['batch']>=1 \
	 and isinstance(d['cases'][0]['stable'], bool)"
# 15 samples a trial: the interval of a median of 5 is about their min to max, so one
# sample delayed by a busy machine (ctest -j2 beside llvmpipe) could bridge two trials
"$tb" run --backend null selftest:behaviour=drift --frames 15 --warmup 5 --trials 3 --out "$out/unstable" \
	--quiet >/dev/null 2>&1
check "trials that disagree are \"stable\": false with the reason; the interval holds every trial" json \
	"$out/unstable/results.json" "cs[0]['stable'] is False and 'disagree' in cs[0]['stable_reason'] \
	 and cs[0]['timing']['spread'] > 0.5 and cs[0]['frame_ms']['ci95'][0] <= min(t['median'] for t in cs[0]['timing']['trials']) \
	 and cs[0]['frame_ms']['ci95'][1] >= max(t['median'] for t in cs[0]['timing']['trials'])"
# TB_BUSY_SHARE=1.01: not judged busy while ctest runs other tests beside this one (bench/run/busy.h)
TB_BUSY_SHARE=1.01 "$tb" run --backend null selftest:behaviour=slow:ms=2 --frames 5 --warmup 5 --trials 3 --out "$out/stable" \
	--quiet >/dev/null 2>&1
check "trials that agree are stable" json "$out/stable/results.json" "cs[0]['stable'] is True and cs[0]['stable_reason'] is None"
check "--warmup N warms up exactly N frames" json "$out/frames/results.json" \
	"d['cases'][0]['warmup']['frames']==2 and d['cases'][0]['warmup']['steady']"
check "by default the warm-up runs until steady: at least 100 frames and 0.1 s" json "$out/pass/results.json" \
	"d['cases'][0]['warmup']['frames']>=100 and d['cases'][0]['warmup']['ms']>=100 \
	 and d['cases'][0]['warmup']['ms'] < 1100"
check "the harness's own cost: an empty frame per backend" json "$out/frames/results.json" \
	"d['backends'][0]['empty_frame_ms']['n']==100 and 0 < d['backends'][0]['empty_frame_ms']['median'] < 1000"
check "every sample's time is kept, in order (frame_ms.samples)" json "$out/frames/results.json" \
	"len(d['cases'][0]['frame_ms']['samples'])==7 \
	 and abs(sorted(d['cases'][0]['frame_ms']['samples'])[3]-d['cases'][0]['frame_ms']['median']) < 1e-9"
"$tb" run --backend null selftest:behaviour=slow:ms=20 --time-cap 0.3 --out "$out/cap" --quiet >/dev/null 2>&1
check "the time cap ends an adaptive run" json "$out/cap/results.json" \
	"5 <= d['cases'][0]['frame_ms']['n'] <= 20 and abs(d['cases'][0]['frame_ms']['median']-20) < 10"

VK_ICD_FILENAMES=/nonexistent.json VK_DRIVER_FILES=/nonexistent.json \
	"$tb" run --backend vk,null selftest:behaviour=pass --out "$out/novk" --quiet >/dev/null 2>&1
check "a backend that cannot start is NOT_SUPPORTED and the others run" json "$out/novk/results.json" \
	"[(c['backend'],c['status']) for c in d['cases']]==[('vk','NOT_SUPPORTED'),('null','PASS')] \
	 and d['cases'][0]['reason'] and d['backends'][0]['started']==False"

"$tb" run --backend null selftest:behaviour=pass --out "$out/quiet" >"$out/stdout.txt" 2>"$out/stderr.txt"
check "no progress line when stderr is not a terminal" sh -c "! grep -q \"\$(printf '\\r')\" '$out/stderr.txt'"
check "the summary table names the case and where results are" sh -c \
	"grep -q 'selftest.pass.*null.*PASS' '$out/stdout.txt' && grep -q 'results: $out/quiet/results.json' '$out/stdout.txt'"
if command -v script >/dev/null 2>&1; then
	script -qec "$tb run --backend null selftest:behaviour=pass --out $out/tty --quiet" /dev/null >"$out/tty.txt" 2>&1
	check "a progress line on a terminal" grep -q '\[1/1\] null selftest.pass' "$out/tty.txt"
fi

finish

#!/bin/sh
# shard.sh TEXBENCH OUTDIR - --shard K/N and texbench merge (issue 12,
# section 4) on the null backend: shards 1/3, 2/3 and 3/3 hold every case of
# the unsharded run exactly once; merged they are one results.json with the
# unsharded run's cases that texbench report reads; merge refuses results of
# another build, suite or size, duplicate cases, missing, truncated and
# other-schema files (exit 2, naming them), and says when a shard is missing.
set -u
tb=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
. "$(dirname "$0")/lib.sh"
fast="--backend null --frames 2 --warmup 0 --trials 1 --quiet"
# ten cases of every status the null backend can give quickly
set -- selftest:behaviour=pass selftest:behaviour=fail selftest:behaviour=unsupported selftest:behaviour=error \
	selftest:behaviour=validate_warning selftest:behaviour=validate_fail selftest:behaviour=images \
	selftest:behaviour=animate selftest:behaviour=images_fail selftest:behaviour=slow:ms=0

# the unsharded run writes the baseline its shards run with
# shellcheck disable=SC2086 # $fast is a list of options
"$tb" run $fast --out "$out/all" --write-expectations "$out/base.txt" "$@" >/dev/null 2>&1
for k in 1 2 3; do
	# shellcheck disable=SC2086
	"$tb" run $fast --shard $k/3 --out "$out/s$k" --expect "$out/base.txt" "$@" >"$out/s$k.log" 2>&1
	echo "exit $?" >>"$out/s$k.log"
done
shards() { # shards PYTHON-EXPRESSION over s (the three shards' results) and a (the unsharded run's)
	python3 -c "import json,sys; a=json.load(open(sys.argv[1])); s=[json.load(open(p)) for p in sys.argv[2:]]; \
		key=lambda d: sorted((x['backend'],x['case'],x['status']) for x in d['cases']); sys.exit(0 if ($1) else 1)" \
		"$out/all/results.json" "$out/s1/results.json" "$out/s2/results.json" "$out/s3/results.json"
}
check "the three shards together hold every case exactly once" \
	shards "sorted(sum((key(x) for x in s), []))==key(a) and len(key(a))==10"
check "the shards differ by one case at most" shards "max(len(x['cases']) for x in s)-min(len(x['cases']) for x in s)<=1"
check "each records its shard and the suite before sharding" \
	shards "[x['shard']['index'] for x in s]==[1,2,3] and all(x['shard']['count']==3 for x in s) and \
	 all(x['suite']==a['suite'] for x in s) and a['suite']['case_count']==10 and a['shard'] is None"
check "round-robin over the sorted names" \
	shards "[[y['case'] for y in x['cases']] for x in s]==[[n for n in [y['case'] for y in a['cases']] \
	 if sorted(y['case'] for y in a['cases']).index(n)%3==k] for k in range(3)]"
check "each shard with the unsharded run's baseline: exit 0" sh -c 'test "$(cat "$1"/s[123].log | grep -c "^exit 0$")" -eq 3' \
	sh "$out"
# The same shard whatever order the command line gives the cases in.
first=$1
shift
# shellcheck disable=SC2086
"$tb" run $fast --shard 2/3 --out "$out/s2_reordered" "$@" "$first" >/dev/null 2>&1
set -- "$first" "$@"
check "a shard does not depend on the order of the cases" json "$out/s2_reordered/results.json" \
	"sorted(x['case'] for x in c)==sorted(x['case'] for x in json.load(open('$out/s2/results.json'))['cases'])"

for bad in 0/3 4/3 x; do # every value refused or taken: test_expect.c
	got=$("$tb" run --backend null --shard "$bad" selftest 2>&1)
	check "--shard $bad: exit 2 naming it" sh -c 'test "$1" -eq 2 && printf "%s" "$2" | grep -qF -- "$3"' sh "$?" "$got" \
		"--shard: bad value '$bad' (expected K/N with 1 <= K <= N, e.g. 2/4)"
done

# Merged: one results.json with the unsharded run's cases, read by report.
"$tb" merge "$out/s1/results.json" "$out/s2/results.json" "$out/s3/results.json" --out "$out/merged" >"$out/merge.log" 2>&1
check "merging the three shards of a run with its baseline: exit 0" test $? -eq 0
check "the merged cases are the unsharded run's" python3 -c "import json,sys; \
	k=lambda p: sorted((x['backend'],x['case'],x['status']) for x in json.load(open(p))['cases']); \
	sys.exit(0 if k(sys.argv[1])==k(sys.argv[2]) else 1)" "$out/merged/results.json" "$out/all/results.json"
check "one whole run: its suite, no shard, the files it came from, the summary rebuilt" json "$out/merged/results.json" \
	"d['schema']=='texbench-results/1' and d['shard'] is None and d['suite']==json.load(open('$out/all/results.json'))['suite'] \
	 and [f['shard']['index'] for f in d['merge']['files']]==[1,2,3] and d['merge']['missing_shards']==[] and \
	 [b['name'] for b in d['backends']]==['null'] and d['expectations']['expected_failures']==4 and \
	 d['expectations']['unexpected_failures']==[]"
"$tb" report "$out/merged/results.json" --markdown "$out/merged.md" --html "$out/merged.html" >/dev/null 2>&1
check "texbench report reads the merged file" sh -c 'test "$1" -eq 0 && grep -q "selftest.images_fail" "$2" && test -s "$3"' \
	sh "$?" "$out/merged.md" "$out/merged.html"
"$tb" compare "$out/all/results.json" "$out/merged/results.json" >"$out/compare.log" 2>&1
check "texbench compare reads it: the same cases, nothing regressed" sh -c 'test "$1" -eq 0 && grep -q "^10 cases compared" "$2"' \
	sh "$?" "$out/compare.log"
"$tb" merge "$out/s1/results.json" "$out/s3/results.json" --out "$out/partial" >"$out/partial.log" 2>&1
check "a missing shard: merged, said, exit 1" sh -c 'test "$1" -eq 1 && grep -qF "shard 2/3 is missing" "$2"' sh "$?" \
	"$out/partial.log"

refused() { # refused NAME FILE...: texbench merge FILE... exits 2 without writing; its output in $out/NAME.log
	name=$1
	shift
	"$tb" merge "$@" --out "$out/refused" >"$out/$name.log" 2>&1
	check "$name: exit 2, nothing written" sh -c 'test "$1" -eq 2 && test ! -e "$2/refused/results.json"' sh "$?" "$out"
}
says() { # says NAME WHAT TEXT: NAME's merge said TEXT
	check "$1: $2" grep -qF -- "$3" "$out/$1.log"
}
edit() { # edit FILE OUT PYTHON-STATEMENT over d
	python3 -c "import json,sys; d=json.load(open(sys.argv[1])); $3; json.dump(d, open(sys.argv[2],'w'))" "$1" "$2"
}
mkdir -p "$out/bad"
# Another build, suite or size: each file against the first, all said at once.
edit "$out/s2/results.json" "$out/bad/commit.json" "d['texbench']['commit']='0000000'"
# shellcheck disable=SC2086
"$tb" run $fast --shard 2/3 --out "$out/other" selftest:behaviour=pass selftest:behaviour=fail >/dev/null 2>&1
edit "$out/s3/results.json" "$out/bad/size.json" "d['environment']['size']['width']=512"
refused mixed "$out/s1/results.json" "$out/bad/commit.json" "$out/other/results.json" "$out/bad/size.json"
says mixed "another texbench build" \
	"'$out/bad/commit.json' has texbench 0.1.0 (commit 0000000), '$out/s1/results.json' 0.1.0 (commit"
says mixed "another suite" "'$out/other/results.json' has suite default of 2 cases (hash"
says mixed "another size" "'$out/bad/size.json' has render size 512x256, '$out/s1/results.json' 256x256"
edit "$out/s2/results.json" "$out/bad/four.json" "d['shard']['count']=4"
refused counts "$out/s1/results.json" "$out/bad/four.json"
says counts "shards of different counts" "'$out/bad/four.json' is a shard of 4, '$out/s1/results.json' of 3"
refused twice "$out/s1/results.json" "$out/s1/results.json"
says twice "a shard twice" "shard 1/3 is both '$out/s1/results.json' and '$out/s1/results.json'"
refused duplicate "$out/all/results.json" "$out/s1/results.json"
says duplicate "a case in two files" \
	"case 'selftest.validate_warning' on null is in '$out/all/results.json' and again in '$out/s1/results.json'"
# Files that cannot be used: each named.
head -c 300 "$out/s2/results.json" >"$out/bad/truncated.json"
edit "$out/s2/results.json" "$out/bad/schema.json" "d['schema']='texbench-results/999'"
refused unusable "$out/s1/results.json" "$out/none.json" "$out/bad/truncated.json" "$out/bad/schema.json"
says unusable "a missing file" "cannot read '$out/none.json'"
says unusable "a truncated file" "'$out/bad/truncated.json' is not JSON"
says unusable "another schema version" "'$out/bad/schema.json' has schema \"texbench-results/999\""
# Shards copied from their machines: their kept images found in their folders.
mkdir -p "$out/moved"
mv "$out/s1" "$out/s2" "$out/s3" "$out/moved/"
"$tb" merge "$out"/moved/s*/results.json --out "$out/merged_moved" >/dev/null 2>&1
check "moved shards: their images found, copied into the merged folder and recorded there" json \
	"$out/merged_moved/results.json" \
	"sum(len(x['images']) for x in c)==20 and all(p.startswith('$out/merged_moved/images/null/') and \
	 __import__('filecmp').cmp(p, p.replace('$out/merged_moved', '$out/moved/s%d' % (1 + sorted(y['case'] for y in c \
	 ).index(x['case']) % 3)), shallow=False) for x in c for p in x['images'].values())"
# The merged folder alone (a CI job's artifact) holds its images: moved, reported.
mv "$out/merged_moved" "$out/artifact"
"$tb" report "$out/artifact/results.json" --html "$out/artifact.html" >/dev/null 2>&1
check "the merged folder moved alone: its report still embeds the images" sh -c \
	'test "$(grep -c "data:image/png" "$1")" -gt 0 && ! grep -q "not kept" "$1"' sh "$out/artifact.html"
# Merged into a shard's own folder: its images are already there, not truncated by a copy onto themselves.
cp -r "$out/moved/s1" "$out/inplace"
"$tb" merge "$out/inplace/results.json" "$out/moved/s2/results.json" "$out/moved/s3/results.json" --out "$out/inplace" \
	>/dev/null 2>&1
check "merged into a shard's folder: its images intact" json "$out/inplace/results.json" \
	"all(__import__('os').path.getsize(p) > 0 for x in c for p in x['images'].values()) and len(c)==len(set(x['case'] for x in c))"
# A results file from elsewhere cannot make merge write outside DIR, nor copy what is not a kept PNG.
mkdir -p "$out/hostile/images/null"
edit "$out/moved/s1/results.json" "$out/hostile/results.json" "img=[x for x in d['cases'] if x['images']][0]['images']; \
	k=sorted(img); img[k[0]]='$out/hostile/images/../../escape.png'; img[k[1]]='$out/hostile/images/null/notpng.png'"
first=$(python3 -c "import json,sys; print(sorted([x for x in json.load(open(sys.argv[1]))['cases'] if x['images']][0]['images'].values())[0])" \
	"$out/moved/s1/results.json")
cp "$first" "$out/escape.png"
echo "not an image" >"$out/hostile/images/null/notpng.png"
"$tb" merge "$out/hostile/results.json" "$out/moved/s2/results.json" "$out/moved/s3/results.json" --out "$out/hostile_out/m" \
	>/dev/null 2>&1
check "merge copies nothing a results file names outside images/ or that is not a PNG" sh -c \
	'test ! -e "$1/escape.png" && test ! -e "$1/m/images/null/notpng.png" && test -s "$2"' sh "$out/hostile_out" \
	"$out/hostile_out/m/results.json"
# Images that cannot be copied: said with the file's name, exit 1, results.json written with where they are.
mkdir -p "$out/nocopy"
: >"$out/nocopy/images"
"$tb" merge "$out"/moved/s*/results.json --out "$out/nocopy" >"$out/nocopy.log" 2>&1
check "an image that cannot be copied: said, exit 1" sh -c 'test "$1" -eq 1 && grep -qF "cannot copy '"'$out/moved/s"'" "$2"' \
	sh "$?" "$out/nocopy.log"
check "... and the results name it where it is" json "$out/nocopy/results.json" \
	"all(p.startswith('$out/moved/s') for x in c for p in x['images'].values())"
got=$("$tb" merge "$out/all/results.json" 2>&1)
check "no --out: exit 2" sh -c 'test "$1" -eq 2 && printf "%s" "$2" | grep -qF -- "--out DIR is required"' sh "$?" "$got"
finish

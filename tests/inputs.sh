#!/bin/sh
# inputs.sh TEXBENCH ASSETDIR OUTDIR - user images through --texture
# (bench/io/inputs.c, bench/io/image.cpp) on the assets bench/io/mkassets.c writes:
# every good format PASSes a filters case on gl and the result names the
# user image; pot=require refuses a 100x60 image with a message naming it
# and its size, and takes a 64x64 one; every bad file (truncated, header
# only, wrong magic, zero or absurd size, unsupported bit depth, empty, a
# folder, missing) FAILs both cases of a run with a reason naming the file,
# exit 1, no CRASH and a results.json; the 65535x65535 one quickly and
# under a 2 GiB address-space cap.
set -u
tb=$1
assets=$2
out=$3
rm -rf "$out"
mkdir -p "$out"
. "$(dirname "$0")/lib.sh"
closeup="filters:view=closeup:min=linear"

# --- good files: each format as --texture ------------------------------------------
for spec in rgb24.bmp:50:32:False rgb24.tga:32:32:False rgba32.tga:32:32:True rgb24_rle.tga:32:32:False \
	rgba32_rle.tga:32:32:True rgba.png:32:32:True npot_100x60.tga:100:60:False photo64.png:64:64:False; do
	f=${spec%%:*} rest=${spec#*:}
	w=${rest%%:*} rest=${rest#*:}
	h=${rest%%:*} alpha=${rest#*:}
	p=$assets/images/$f
	"$tb" run --backend gl "$closeup" --texture "$p" --out "$out/good_$f" --quiet >/dev/null 2>&1
	rc=$?
	check "$f as --texture passes (exit $rc)" json "$out/good_$f/results.json" \
		"$rc==0 and [x['status'] for x in c]==['PASS']"
	check "$f: the result states the user image" json "$out/good_$f/results.json" \
		"c[0]['metrics']['input']=={'path':'$p','width':$w,'height':$h,'pot':$w&($w-1)==0 and $h&($h-1)==0,
		 'alpha':$alpha,'user':True,'device_npot':True}"
done
"$tb" run --backend gl filters:min=linear_mipmap_linear --texture "$assets/images/photo64.png" \
	--out "$out/floor" --quiet >/dev/null 2>&1
rc=$?
check "the floor with a user image and its box chain passes (exit $rc)" json "$out/floor/results.json" \
	"$rc==0 and [x['status'] for x in c]==['PASS'] and c[0]['metrics']['input']['user']"
"$tb" run --backend gl "$closeup" --out "$out/builtin" --quiet >/dev/null 2>&1
check "without --texture no input is recorded and the name is unchanged" json "$out/builtin/results.json" \
	"c[0]['status']=='PASS' and 'input' not in c[0].get('metrics',{}) \
	 and c[0]['case']=='filters.closeup.min_linear.mag_linear.repeat.pot'"

# --- pot=require -------------------------------------------------------------------
"$tb" run --backend gl "$closeup:pot=require" --texture "$assets/images/npot_100x60.tga" \
	--out "$out/pot_npot" --quiet >/dev/null 2>&1
rc=$?
check "pot=require refuses 100x60 (exit $rc)" json "$out/pot_npot/results.json" \
	"$rc==1 and c[0]['status']=='FAIL' and \"texture '$assets/images/npot_100x60.tga' is 100x60: pot=require\" in c[0]['reason'] \
	 and c[0]['case'].endswith('.pot_require')"
"$tb" run --backend gl "$closeup:pot=require" --texture "$assets/images/photo64.png" \
	--out "$out/pot_pot" --quiet >/dev/null 2>&1
rc=$?
check "pot=require takes 64x64 (exit $rc)" json "$out/pot_pot/results.json" "$rc==0 and c[0]['status']=='PASS'"

# --- bad files: two cases, both FAIL with the file named ---------------------------
mkdir -p "$out/bad"
for spec in truncated.tga:"cannot read" header_only.tga:"cannot read" wrong_magic.png:"cannot read" \
	wrong_magic.bmp:"cannot read" zero.tga:"zero dimensions" huge.tga:"declared size 65535x65535 exceeds" \
	bits7.bmp:"bit depth: 7" bits12.tga:"12 bits per pixel" empty.png:"empty file" dir.png:"is a directory" \
	missing.tga:"not found"; do
	f=${spec%%:*} why=${spec#*:}
	p=$assets/bad/$f
	"$tb" run --backend gl "$closeup" "$closeup:mag=nearest" --texture "$p" --out "$out/bad/$f" --quiet \
		>"$out/bad/$f.log" 2>&1
	rc=$?
	check "$f: exit 1, both cases FAIL naming the file ($why), results.json written (exit $rc)" \
		json "$out/bad/$f/results.json" \
		"$rc==1 and [x['status'] for x in c]==['FAIL','FAIL'] \
		 and all(\"'$p'\" in x['reason'] and '$why' in x['reason'] for x in c) \
		 and all(x['metrics']['input']['path']=='$p' and x['metrics']['input']['user'] for x in c)"
done

# --- the absurd size: fast and under a memory cap ------------------------------------
# (not under AddressSanitizer, TB_SANITIZE=1 from make test-sanitize: its
# shadow memory cannot be reserved under a 2 GiB address-space cap)
if [ -z "${TB_SANITIZE:-}" ]; then
	start=$(date +%s)
	(ulimit -v 2097152 && exec timeout 20 "$tb" run --backend null "$closeup" "$closeup:mag=nearest" \
		--texture "$assets/bad/huge.tga" --out "$out/huge_capped" --quiet) >"$out/huge_capped.log" 2>&1
	rc=$?
	secs=$(($(date +%s) - start))
	check "65535x65535 under a 2 GiB cap: FAIL, FAIL, exit 1 in ${secs}s" json "$out/huge_capped/results.json" \
		"$rc==1 and $secs<=10 and [x['status'] for x in c]==['FAIL','FAIL'] and 'exceeds' in c[0]['reason']"
else
	echo "note: the 2 GiB address-space cap is not tried under AddressSanitizer"
fi

finish

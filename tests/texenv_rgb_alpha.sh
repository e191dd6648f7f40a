#!/bin/sh
# texenv_rgb_alpha.sh TEXBENCH DEFECTS OUTDIR - texenv's RGB cases can fail
# on a device that samples an RGB texture's stored alpha instead of 1: the
# technique uploads alpha 0..128 into its RGB textures and computes the RGB
# rows from the sampled alpha. DEFECTS is tests/defects/texenv_alpha (the
# --shader-dir overlay); under --define TB_DEFECT_RGB_STORED_ALPHA its
# shader replaces the sampled alpha with the uploaded one. On gl and vk,
# each RGB shader case must FAIL with the defect and pass (PASS or
# QUALITY_WARNING) with the same overlay without it; the RGBA cases, whose
# alpha is stored and sampled alike, must pass both ways. Exit 77 (skip)
# when neither backend starts.
set -u
tb=$1
defects=$2
out=$3
rm -rf "$out"
mkdir -p "$out"
. "$(dirname "$0")/lib.sh"

# The overlay is the clean shader plus the defect: without its header and
# its TB_DEFECT_RGB_STORED_ALPHA blocks it must equal shaders/texenv/quad.frag.
body() { sed -n '/^layout(std140/,$p' "$1" | sed '/^#ifdef TB_DEFECT_RGB_STORED_ALPHA/,/^#endif/d' | grep -v '^$'; }
same_body() { body "$1" >"$out/a.frag" && body "$2" >"$out/b.frag" && diff "$out/a.frag" "$out/b.frag"; }
check "the overlay is shaders/texenv/quad.frag plus the defect" \
	same_body "$defects/texenv/quad.frag" "$(dirname "$0")/../shaders/texenv/quad.frag"

started=0
for be in gl vk; do
	for run in clean planted; do
		def=
		[ "$run" = planted ] && def="--define TB_DEFECT_RGB_STORED_ALPHA"
		# shellcheck disable=SC2086 # $def is empty or two words
		"$tb" run --backend "$be" --frames 1 --warmup 0 --trials 1 --no-quality --quiet --shader-dir "$defects" $def \
			--out "$out/$be.$run" --case 'texenv.*.shader' >"$out/$be.$run.log" 2>&1
	done
	if ! json "$out/$be.clean/results.json" "d['backends'][0]['started']" >/dev/null 2>&1; then
		echo "skip $be: it did not start"
		continue
	fi
	started=$((started + 1))
	for mode in replace modulate decal blend; do
		rgb="texenv.$mode.rgb.shader"
		rgba="texenv.$mode.rgba.shader"
		check "$be $rgb passes without the defect" json "$out/$be.clean/results.json" \
			"[x['status'] for x in c if x['case']=='$rgb'] in (['PASS'], ['QUALITY_WARNING'])"
		check "$be $rgb FAILs when the stored alpha is sampled" json "$out/$be.planted/results.json" \
			"[x['status'] for x in c if x['case']=='$rgb']==['FAIL'] and \
			 [x['verify']['failed_pixels'] for x in c if x['case']=='$rgb'][0] > 0"
		check "$be $rgba passes with the define (its alpha is stored and sampled)" \
			json "$out/$be.planted/results.json" \
			"[x['status'] for x in c if x['case']=='$rgba'] in (['PASS'], ['QUALITY_WARNING'])"
	done
done
[ "$started" -gt 0 ] || { echo "skip: neither gl nor vk started"; exit 77; }
finish

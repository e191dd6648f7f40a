#!/bin/sh
# mkseeds.sh - the fuzz targets' seed corpora.
#
#   sh fuzz/mkseeds.sh OUT ASSETS             # OUT/image: the build's assets (the normal build's replay test)
#   sh fuzz/mkseeds.sh OUT ASSETS TEXBENCH    # every target's corpus (make fuzz)
#
# OUT/image/: every image and bad image the build wrote into ASSETS
# (bench/io/mkassets.c), each behind the selector byte fuzz_image.c reads
# for its extension; with TEXBENCH, also conversions of two of them by
# oiiotool to the other formats OpenImageIO writes here (when oiiotool is
# installed: scripts/setup.sh fuzz).
# With TEXBENCH, OUT/<target>/ for the text targets: fuzz/seeds/<target>/
# from git; for results, also a fresh null run's results.json, its two
# shards and two runs joined by a form feed (fuzz_results.c's separator).
set -eu

OUT=$1
ASSETS=$2
TEXBENCH=${3:-}
HERE=$(cd "$(dirname "$0")" && pwd)

# The extensions in the order of fuzz_image.c's table: a file's seed is its
# index as one byte, then the file.
EXTS="png bmp tga jpg ppm hdr tif exr gif pgm pbm psd dds ico sgi rla pic iff dpx cin fits webp zfile jp2 heic dng dcm"

index_of() {
	i=0
	for e in $EXTS; do
		if [ "$e" = "$1" ]; then
			echo $i
			return
		fi
		i=$((i + 1))
	done
	echo 0
}

# seed FILE EXT NAME: OUT/image/NAME = selector byte for EXT + FILE
seed() {
	n=$(index_of "$2")
	# shellcheck disable=SC2059 # the format is the byte's octal escape
	{ printf "$(printf '\\%03o' "$n")"; cat "$1"; } > "$OUT/image/$3"
}

rm -rf "$OUT"
mkdir -p "$OUT/image"
for f in "$ASSETS"/images/* "$ASSETS"/bad/* "$ASSETS"/mip/brick.tga "$ASSETS"/mip/brick1.tga; do
	[ -f "$f" ] || continue
	name=$(basename "$f")
	ext=${name##*.}
	seed "$f" "$ext" "$(basename "$(dirname "$f")")_$name"
done

if [ -z "$TEXBENCH" ]; then
	exit 0
fi

if command -v oiiotool > /dev/null 2>&1; then
	tmp=$(mktemp -d)
	for src in "$ASSETS"/images/rgba.png "$ASSETS"/images/npot_100x60.tga; do
		base=$(basename "$src" | sed 's/\..*//')
		for ext in jpg ppm hdr tif exr gif pgm pbm sgi rla iff dpx fits webp zfile jp2 ico bmp; do
			if oiiotool "$src" -o "$tmp/$base.$ext" > /dev/null 2>&1; then
				seed "$tmp/$base.$ext" "$ext" "conv_$base.$ext"
			fi
		done
	done
	rm -rf "$tmp"
fi

for t in params cli rules results cube_faces; do
	mkdir -p "$OUT/$t"
	for f in "$HERE/seeds/$t"/*; do
		if [ -f "$f" ]; then cp "$f" "$OUT/$t/"; fi
	done
done

# A null run: the first default cases of filters, texenv, a failing and a
# crashing selftest case (its crash report), short timings; texenv's two
# shards; texenv at another size.
run=$(mktemp -d)
nullrun() {
	out=$1
	shift
	"$TEXBENCH" run --backend null --frames 2 --warmup 0 --trials 1 --quiet --no-quality --out "$run/$out" "$@" \
		> /dev/null 2>&1 || true
}
nullrun all --case 'filters.min_linear_mipmap_linear.*' --case 'texenv.*' --case 'selftest.*' filters texenv \
	selftest:behaviour=fail selftest:behaviour=abort
nullrun s1 --shard 1/2 texenv
nullrun s2 --shard 2/2 texenv
nullrun small --size 64x64 texenv
if [ -f "$run/all/results.json" ]; then
	cp "$run/all/results.json" "$OUT/results/run_null.json"
fi
if [ -f "$run/s1/results.json" ] && [ -f "$run/s2/results.json" ]; then
	{ cat "$run/s1/results.json"; printf '\f'; cat "$run/s2/results.json"; } > "$OUT/results/run_shards.json"
fi
if [ -f "$run/all/results.json" ] && [ -f "$run/small/results.json" ]; then
	{ cat "$run/all/results.json"; printf '\f'; cat "$run/small/results.json"; } > "$OUT/results/run_two.json"
fi
rm -rf "$run"

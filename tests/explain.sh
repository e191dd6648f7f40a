#!/bin/sh
# explain.sh TEXBENCH OUTDIR DEFECTS - `texbench explain` and `run --explain`: a
# planted defect (one mip level too coarse, TB_DEFECT_WRONG_LEVEL in the
# shaders of DEFECTS, tests/defects) FAILs a
# trilinear floor on gl; explaining one of its red mask pixels reruns the
# case and says why it was refused (the lookup's LOD interval and allowed
# colours, "refused" under both profiles); a sky pixel is accepted as the
# clear colour; a clean run's pixel is accepted by its own fragment; bad
# input is said and exits 2.
. "$(dirname "$0")/lib.sh"
tb=$1
out=$2
defects=$3
rm -rf "$out"
mkdir -p "$out"
case=filters.min_linear_mipmap_linear.mag_linear.repeat.pot
"$tb" run --backend gl --size 96x96 --frames 1 --warmup 0 --trials 1 --no-quality --quiet --define TB_DEFECT_WRONG_LEVEL \
	--shader-dir "$defects" --out "$out/planted" --case "$case" >/dev/null 2>&1
check "the planted defect FAILs" json "$out/planted/results.json" "c[0]['status']=='FAIL'"
# the first red pixel of the mask, row 0 at the bottom as the verifier counts
px=$(python3 - "$out/planted/results.json" <<'PY'
import json, sys, zlib, struct
c = json.load(open(sys.argv[1]))["cases"][0]
data = open(c["images"]["mask"], "rb").read()
# a plain PNG reader: RGBA8, no interlace (what texbench writes)
pos, idat, w, h = 8, b"", 0, 0
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    if kind == b"IHDR":
        w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
        bpp = {6: 4, 2: 3}[ctype]
    elif kind == b"IDAT":
        idat += body
    pos += 12 + n
raw, rows, prev = zlib.decompress(idat), [], bytearray(w * bpp)
for y in range(h):
    f, line = raw[y * (w * bpp + 1)], bytearray(raw[y * (w * bpp + 1) + 1:(y + 1) * (w * bpp + 1)])
    for i in range(len(line)):
        a = line[i - bpp] if i >= bpp else 0
        b = prev[i]
        cc = prev[i - bpp] if i >= bpp else 0
        if f == 1: line[i] = (line[i] + a) & 255
        elif f == 2: line[i] = (line[i] + b) & 255
        elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - cc; pa, pb, pc = abs(p - a), abs(p - b), abs(p - cc)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else cc)) & 255
    rows.append(line); prev = line
for y in range(h):
    for x in range(w):
        if tuple(rows[y][x * bpp:x * bpp + 3]) == (255, 0, 0):
            print("%d,%d" % (x, h - 1 - y)); sys.exit(0)
PY
)
check "the mask has a red pixel ($px)" test -n "$px"
"$tb" explain "$out/planted/results.json" "$case" --pixel "$px" --backend gl >"$out/failed.txt" 2>&1
rc=$?
check "explain of a failed pixel exits as its rerun does (1: the case FAILs)" test "$rc" -eq 1
check "it reruns the case with the run's define" grep -q "rerunning $case on gl" "$out/failed.txt"
check "it gives the lookup's LOD interval" grep -q "lambda \[" "$out/failed.txt"
check "it gives the allowed colours" grep -q "colours allowed: R" "$out/failed.txt"
check "refused under strict" grep -q "verdict under strict: refused" "$out/failed.txt"
check "refused under relaxed" grep -q "verdict under relaxed: refused" "$out/failed.txt"
"$tb" explain "$out/planted/results.json" "$case" --pixel 3,92 >"$out/sky.txt" 2>&1
check "a sky pixel: the clear colour" grep -q "verdict under strict: accepted by the clear colour" "$out/sky.txt"
"$tb" run --backend gl --size 96x96 --frames 1 --warmup 0 --trials 1 --no-quality --quiet --out "$out/clean" --case "$case" \
	--explain "$px" >"$out/clean.txt" 2>&1
check "run --explain on a clean run: its own fragment" \
	sh -c "grep -q 'verdict under strict: accepted by its own fragment' '$out/clean.txt' || \
	       grep -q 'fast path (every channel within [0-9.]* of the reference): yes' '$out/clean.txt'"
"$tb" explain "$out/planted/results.json" nosuch.case --pixel 1,1 >"$out/bad1.txt" 2>&1
check "an unknown case is said (exit 2)" sh -c "test $? -eq 2 && grep -q \"no case 'nosuch.case'\" '$out/bad1.txt'"
"$tb" explain "$out/planted/results.json" "$case" --pixel 12 >"$out/bad2.txt" 2>&1
check "a bad --pixel is said (exit 2)" sh -c "test $? -eq 2 && grep -q -- \"--pixel: bad value '12'\" '$out/bad2.txt'"
"$tb" run --backend null --explain 1 --out "$out/bad3" >"$out/bad3.txt" 2>&1
check "a bad --explain is said (exit 2)" sh -c "test $? -eq 2 && grep -q -- \"--explain: bad value '1'\" '$out/bad3.txt'"
finish

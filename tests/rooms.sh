#!/bin/sh
# rooms.sh SOURCEDIR OUTDIR - the rooms' include rule (scripts/rooms.py,
# issue 22): the tree has no forbidden include beyond its baseline
# (scripts/rooms.baseline, which only shrinks); a planted upward include
# (render including run) and a sideways one (judge including scene) fail
# the check, and so does a baseline line that no longer occurs.
set -u
src=$1
out=$2
rm -rf "$out"
mkdir -p "$out/tree/bench/render" "$out/tree/bench/judge" "$out/tree/bench/run"
. "$(dirname "$0")/lib.sh"
python3 "$src/scripts/rooms.py" "$src" --baseline "$src/scripts/rooms.baseline" >"$out/head.txt" 2>&1
check "the tree keeps the rule, its baseline aside (exit $?)" test $? -eq 0
printf '#include "bench/render/render.h"\n' >"$out/tree/bench/run/fine.c"
python3 "$src/scripts/rooms.py" "$out/tree" >"$out/fine.txt" 2>&1
check "a downward include is allowed" test $? -eq 0
printf '#include "bench/run/harness.h"\n' >"$out/tree/bench/render/up.c"
printf '#include "bench/scene/floor.h"\n' >"$out/tree/bench/judge/side.c"
python3 "$src/scripts/rooms.py" "$out/tree" >"$out/planted.txt" 2>&1
rc=$?
check "a planted upward and sideways include fail the check (exit $rc)" test $rc -eq 1
check "the upward one is named" grep -q "NEW    bench/render/up.c: includes bench/run/harness.h (bench/render -> bench/run, up)" \
	"$out/planted.txt"
check "the sideways one is named" grep -q "bench/judge/side.c: includes bench/scene/floor.h (bench/judge -> bench/scene, sideways)" \
	"$out/planted.txt"
printf 'bench/render/gone.c: includes bench/run/run.h (bench/render -> bench/run, up)\n' >"$out/stale.baseline"
rm "$out/tree/bench/render/up.c" "$out/tree/bench/judge/side.c"
python3 "$src/scripts/rooms.py" "$out/tree" --baseline "$out/stale.baseline" >"$out/stale.txt" 2>&1
check "a baseline line that no longer occurs fails (it only shrinks)" test $? -eq 1
finish

#!/bin/sh
# cli.sh TEXBENCH - the command line: help, version, list, usage errors
# with messages that name the bad value and list the allowed ones.
set -u
tb=$1
. "$(dirname "$0")/lib.sh"
expect() { # expect NAME STATUS PATTERN COMMAND... : exit status and output
	name=$1 want=$2 pattern=$3
	shift 3
	got_out=$("$@" 2>&1)
	got=$?
	if [ "$got" -eq "$want" ] && printf '%s' "$got_out" | grep -q -- "$pattern"; then
		echo "ok   $name"
	else
		echo "FAIL $name: exit $got (want $want), output:"
		printf '%s\n' "$got_out" | head -5
		fails=$((fails + 1))
	fi
}
expect "--help" 0 "texbench run" "$tb" --help
expect "--version" 0 "texbench 0" "$tb" --version
expect "no command" 2 "usage" "$tb"
expect "unknown command" 2 "unknown command 'bogus'" "$tb" bogus
expect "list shows filters and its options" 0 "min_linear_mipmap_linear.mag_linear.repeat.npot" "$tb" list
expect "list shows allowed values" 0 "repeat|clamp_to_edge|clamp_to_border|mirrored_repeat" "$tb" list
# shellcheck disable=SC2016 # $1 is the inner shell's: texbench's path
check "list hides the self-test" sh -c '! "$1" list | grep -q selftest' sh "$tb"
expect "list --all shows the self-test" 0 "selftest" "$tb" list --all
expect "unknown backend" 2 "unknown backend 'dx12' (allowed: gl, gl:egl, gl:compat, vk, null)" "$tb" run --backend gl,dx12
expect "bad size" 2 "--size: bad value '256'" "$tb" run --size 256
expect "size too large" 2 "--size: bad value '8192x8192' (expected WxH, each 8..4096" "$tb" run --size 8192x8192
expect "bad frames" 2 "--frames: bad value 'many'" "$tb" run --frames many
expect "bad time cap" 2 "--time-cap: bad value '-1'" "$tb" run --time-cap -1
expect "missing value" 2 "option '--out' needs a value" "$tb" run --out
expect "unknown option" 2 "unknown option '--fast'" "$tb" run --fast
expect "unknown technique" 2 "unknown technique 'blur' (techniques: filters" "$tb" run blur
expect "bad option value" 2 "option 'wrap' has no value 'tile' (allowed: repeat|clamp_to_edge" "$tb" run filters:wrap=tile
expect "bad number" 2 "option 'bias' has value 'lots', expected a number in \[-4, 4\]" "$tb" run filters:bias=lots
expect "number out of range" 2 "option 'bias' has value '9', expected a number in \[-4, 4\]" "$tb" run filters:bias=9
expect "unknown technique option" 2 "unknown option 'wrapp' (options: view, min, mag, wrap" "$tb" run filters:wrapp=repeat
expect "glob matching nothing" 2 "--case 'nothing.*' matches no case" "$tb" run --case 'nothing.*'
expect "golden rejects run options" 2 "golden: unknown argument '--frames'" "$tb" golden --frames 3
# The golden check must be able to fail: a golden replaced by another case's image.
gd=$(mktemp -d)
"$tb" golden --update --dir "$gd" --case 'filters.closeup.*' >/dev/null 2>&1
expect "goldens written to a folder match" 0 "6 of 6 cases match" "$tb" golden --dir "$gd" --case 'filters.closeup.*'
cp "$gd/filters/filters.closeup.min_linear.mag_nearest.repeat.pot.png" "$gd/filters/filters.closeup.min_linear.mag_linear.clamp_to_edge.pot.png"
expect "a golden that no longer matches fails, naming the case" 1 "filters.closeup.min_linear.mag_linear.clamp_to_edge.pot:.*differ" \
	"$tb" golden --dir "$gd" --case 'filters.closeup.*'
rm -f "$gd/filters/filters.closeup.min_linear.mag_linear.repeat.npot.png"
expect "a missing golden fails, naming the file" 1 "filters.closeup.min_linear.mag_linear.repeat.npot.png': not found" \
	"$tb" golden --dir "$gd" --case 'filters.closeup.*'
rm -rf "$gd"
finish

#!/bin/sh
# help.sh TEXBENCH OUTDIR - help and usage (issue 21, sections 4 and 6):
# every subcommand's --help and -h print its usage and exit 0 without
# running, opening or writing anything (ab --help starts no round);
# --version names the version and the commit; usage errors name the option
# and the form it expects and say which --help to read; a misspelt
# technique, option, value, backend, command or case name gets the nearest
# valid one, never a hidden test technique; a case name as `list` prints
# it runs that case (on the null backend); --backend gl,gl is refused;
# `report X.json` alone writes report.html beside X.json. A few seconds.
set -u
tb=$1
out=$2
. "$(dirname "$0")/lib.sh"
rm -rf "$out"
mkdir -p "$out"
# expect NAME STATUS PATTERN COMMAND...: exit status, and PATTERN (grep -E) in stdout and stderr
expect() {
	name=$1 want=$2 pattern=$3
	shift 3
	got_out=$("$@" 2>&1)
	got=$?
	if [ "$got" -eq "$want" ] && printf '%s' "$got_out" | grep -q -E -- "$pattern"; then
		echo "ok   $name"
	else
		echo "FAIL $name: exit $got (want $want, and /$pattern/), output:"
		printf '%s\n' "$got_out" | head -6
		fails=$((fails + 1))
	fi
}
# absent NAME PATTERN COMMAND...: PATTERN (grep -F) nowhere in the output
absent() {
	name=$1 pattern=$2
	shift 2
	got_out=$("$@" 2>&1)
	if printf '%s' "$got_out" | grep -q -F -- "$pattern"; then
		echo "FAIL $name: '$pattern' in:"
		printf '%s\n' "$got_out" | head -6
		fails=$((fails + 1))
	else
		echo "ok   $name"
	fi
}

# saw NAME PATTERN: PATTERN (grep -E) in the last expect's output, without running again
saw() {
	if printf '%s' "$got_out" | grep -q -E -- "$2"; then echo "ok   $1"; else echo "FAIL $1"; fails=$((fails + 1)); fi
}

# --- every subcommand's help, from an empty folder that must stay empty ---
here=$out/cwd
mkdir -p "$here"
# (each texbench process costs about 0.3 s of start-up here: -h on a few)
for word in list:--help run:--help golden:--help caps:--help recommend:--help report:--help compare:--help \
	ab:--help merge:--help explain:--help run:-h ab:-h caps:-h; do
	cmd=${word%%:*} flag=${word#*:}
	# shellcheck disable=SC2016 # $1.. are the inner shell's
	expect "$cmd $flag: its usage, exit 0" 0 "usage: texbench $cmd" sh -c 'cd "$1" && "$2" "$3" "$4"' sh \
		"$here" "$tb" "$cmd" "$flag"
done
# --help after other arguments still wins, before any of them is looked at
expect "run --backend null filters --help: the help, not a run" 0 "^run options:" "$tb" run --backend null filters --help
expect "run --bogus --help: the help, not a usage error" 0 "usage: texbench run" "$tb" run --bogus --help
start=$(date +%s)
# shellcheck disable=SC2016
expect "ab --help starts no round" 0 "usage: texbench ab" sh -c 'cd "$1" && "$2" ab --backend null --rounds 3 --help filters' \
	sh "$here" "$tb"
check "ab --help is fast (under 3 s)" test $(($(date +%s) - start)) -lt 3
check "no --help wrote anything (no ab/, results/ folder)" test -z "$(ls -A "$here")"
expect "run --help lists every run option" 0 "--write-expectations FILE" "$tb" run --help
saw "run --help says what a CASE word is" "dotted case name"
saw "run --help gives the exit status" "^Exit status: 0 nothing failed"
absent "golden --help has no run-only option" "--frames" "$tb" golden --help
saw "golden --help lists golden's options" "^  --update "
expect "texbench --help: every command, and where their options are" 0 "texbench COMMAND --help" "$tb" --help
saw "texbench --help: run's usage" "texbench run \[options\]"
expect "texbench help run is run --help" 0 "^run options:" "$tb" help run
expect "texbench alone: the usage, exit 2" 2 "usage: texbench list" "$tb"

# --- the version ---
expect "--version: the version and the commit" 0 "^texbench [0-9]+\.[0-9]+\.[0-9]+ \(commit ([0-9a-f]{7,}|unknown)\)$" \
	"$tb" --version

# --- usage errors: the option, its form or values, the help to read ---
expect "a bad value names the option and the form" 2 \
	"--frames: bad value 'many' \(expected an integer 1..1000000\)" "$tb" run --frames many
saw "... and says which help" "^\(see texbench run --help\)$"
expect "a missing value names the option's form" 2 "option '--out' needs a value \(--out DIR\)" "$tb" run --out
expect "a golden option error points to golden's help" 2 "see texbench golden --help" "$tb" golden --frames 3
expect "list points to list's help" 2 "see texbench list --help" "$tb" list --bogus
expect "an unknown command points to texbench --help" 2 "see texbench --help" "$tb" bogus
expect "caps points to caps's help" 2 "see texbench caps --help" "$tb" caps --bogus
expect "recommend points to recommend's help" 2 "see texbench recommend --help" "$tb" recommend
expect "report points to report's help" 2 "see texbench report --help" "$tb" report --bogus
expect "merge points to merge's help" 2 "see texbench merge --help" "$tb" merge
expect "explain points to explain's help" 2 "see texbench explain --help" "$tb" explain
expect "ab points to ab's help" 2 "see texbench ab --help" "$tb" ab --rounds 0 filters

# --- did you mean ---
expect "a misspelt technique" 2 "unknown technique 'filtres'.*did you mean 'filters'\?" "$tb" run filtres
expect "a misspelt technique option" 2 "unknown option 'wrapp'.*did you mean 'wrap'\?" "$tb" run filters:wrapp=repeat
expect "a misspelt option value" 2 "has no value 'repaet'.*did you mean 'repeat'\?" "$tb" run filters:wrap=repaet
expect "a value written in part" 2 "did you mean 'closeup'\?" "$tb" run filters:view=close
expect "a misspelt run option" 2 "unknown option '--frame'; did you mean '--frames'\?" "$tb" run --frame 3
expect "two neighbours swapped" 2 "did you mean '--quiet'\?" "$tb" run --quite
expect "a misspelt backend" 2 "unknown backend 'vkk'.*did you mean 'vk'\?" "$tb" run --backend gl,vkk
expect "a misspelt suite" 2 "did you mean 'full'\?" "$tb" run --suite ful
expect "a misspelt command" 2 "unknown command 'rn'.*did you mean 'run'\?" "$tb" rn
expect "a misspelt report output" 2 "did you mean '--html'\?" "$tb" report --htm x.html
expect "nothing near: no guess" 2 "unknown option '--fast'$" "$tb" run --fast
# hidden test techniques are never offered, nor listed
absent "selftst: selftest is not suggested" "selftest" "$tb" run selftst
absent "selftes: not even as a name written in part" "selftest" "$tb" run selftes
absent "lit_toru: lit_torus is not suggested" "lit_torus" "$tb" run lit_toru
expect "... yet a hidden technique named in full still runs" 0 "results:" \
	"$tb" run --backend null --frames 1 --warmup 0 --trials 1 --out "$out/hidden" selftest:behaviour=pass

# --- the same backend twice ---
expect "--backend gl,gl is refused" 2 "'gl' is named twice in 'gl,gl'" "$tb" run --backend gl,gl
expect "--backend null,null=GLOB is refused" 2 "'null' is named twice" "$tb" run --backend 'null,null=selftest.*'

# --- a case name as `texbench list` prints it ---
case_name=$("$tb" list | sed -n 's/^    \(filters\.closeup\.[^ ]*\)$/\1/p' | head -1)
check "list prints a filters.closeup case name ($case_name)" test -n "$case_name"
"$tb" run --backend null --frames 1 --warmup 0 --trials 1 --no-quality --quiet --out "$out/one" "$case_name" \
	>"$out/one.log" 2>&1
check "run CASE runs that one case" json "$out/one/results.json" "[x['case'] for x in c] == ['$case_name']"
full_only=filters.min_linear_mipmap_linear.mag_linear.repeat.pot.base3
"$tb" run --backend null --frames 1 --warmup 0 --trials 1 --no-quality --quiet --out "$out/full" "$full_only" \
	selftest:behaviour=pass >"$out/full.log" 2>&1
check "a full-suite case name runs too, beside a TECHNIQUE:OPTIONS word" json "$out/full/results.json" \
	"sorted(x['case'] for x in c) == sorted(['$full_only', 'selftest.pass'])"
expect "a misspelt case name gets the nearest" 2 "not a case of filters.*did you mean '$case_name'\?" \
	"$tb" run "${case_name}x"
expect "a pattern as a word says --case" 2 "use --case|with --case 'filters.closeup.\*'" "$tb" run 'filters.closeup.*'
expect "a case name with options is refused" 2 "a case name takes no options" "$tb" run "$case_name:wrap=repeat"

# --- report X.json alone: report.html beside it ---
mkdir -p "$out/elsewhere"
# shellcheck disable=SC2016
expect "report X.json writes report.html beside X.json and says where" 0 "report: $out/one/report.html" \
	sh -c 'cd "$1" && "$2" report "$3"' sh "$out/elsewhere" "$tb" "$out/one/results.json"
check "... there, and not in the current folder" test -s "$out/one/report.html" -a -z "$(ls -A "$out/elsewhere")"
finish

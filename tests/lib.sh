# lib.sh - what the shell tests share: named checks that keep going, JSON
# assertions, the closing count. Sourced, not run:
#
#   . "$(dirname "$0")/lib.sh"
#   check "a passing case exits 0" test $? -eq 0
#   check "it PASSes" json "$out/results.json" "c[0]['status']=='PASS'"
#   finish                      # prints "N failed"; the script's status
#
# A check prints "ok   NAME" or "FAIL NAME" and counts failures in $fails.
# shellcheck shell=sh

fails=0

check() { # check NAME COMMAND...: COMMAND's exit status decides
	name=$1
	shift
	if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fails=$((fails + 1)); fi
}

# jq-like checks with python3 (a dependency of python3-glad).
json() { # json FILE PYTHON-EXPRESSION over d (the file) and c, cs (d['cases'] when it has them)
	[ -f "$1" ] || { echo "    no $1"; return 1; }
	python3 -c "import json,sys; d=json.load(open(sys.argv[1])); c=cs=d.get('cases') if isinstance(d, dict) else None; \
		sys.exit(0 if ($2) else 1)" "$1" ||
		{ python3 -c "import json,sys; [print('   ', x['case'], x['status'], x['reason'], x.get('metrics')) for x in json.load(open(sys.argv[1]))['cases']]" "$1" 2>/dev/null; false; }
}

jsonl() { # jsonl FILE PYTHON-EXPRESSION over rows (one JSON object a line)
	python3 -c "import json,sys; rows=[json.loads(l) for l in open(sys.argv[1])]; sys.exit(0 if ($2) else 1)" "$1"
}

finish() { # the last command of a test: the count, and its exit status
	echo "$fails failed"
	test "$fails" -eq 0
}

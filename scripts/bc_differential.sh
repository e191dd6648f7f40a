#!/bin/sh
# bc_differential.sh [BUILD] [BLOCKS] - the reference's BC1-BC5 decoders
# against libsquish's at length: BLOCKS random blocks of each format
# (default 50 million; make test runs a million, tests/test_bc.c).
set -eu
build=${1:-build}
blocks=${2:-50000000}
cmake --build "$build" --target test_bc >/dev/null
exec "$build/tests/test_bc" "$blocks"

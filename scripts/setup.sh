#!/bin/sh
# setup.sh - installs the Debian packages texbench needs, if any are missing.
# Idempotent: with everything present it only checks. As root it runs
# apt-get; otherwise it prints the exact command to run and stops.
set -eu

PACKAGES="build-essential cmake pkg-config python3-glad libosmesa6-dev libegl-dev libegl1-mesa-dev libgl-dev \
mesa-vulkan-drivers libvulkan-dev glslang-dev glslang-tools libopenimageio-dev libcjson-dev python3-skimage \
chromium vulkan-validationlayers libsquish-dev"

# `setup.sh fuzz` (make fuzz) instead: clang with its libFuzzer and sanitizer
# runtimes (libclang-rt-14-dev; libfuzzer-14-dev is not needed for
# -fsanitize=fuzzer) and oiiotool for the image seeds in more formats.
# make run and make test never ask for these.
if [ "${1:-}" = fuzz ]; then
	PACKAGES="clang-14 libclang-rt-14-dev openimageio-tools"
fi

missing=""
for p in $PACKAGES; do
	if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
		missing="$missing $p"
	fi
done

if [ -z "$missing" ]; then
	exit 0
fi

echo "texbench: missing Debian packages:$missing"
if [ "$(id -u)" -ne 0 ]; then
	echo "texbench: run as root, then try again:"
	echo "  sudo apt-get install -y --no-install-recommends$missing"
	exit 1
fi
export DEBIAN_FRONTEND=noninteractive
if ! apt-get install -y --no-install-recommends $missing; then
	echo "texbench: apt-get install failed; refreshing the package lists and retrying"
	apt-get update
	apt-get install -y --no-install-recommends $missing
fi

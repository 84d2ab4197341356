#!/usr/bin/env bash
# Installs the Debian packages selfcal needs, when they are missing.
# As root it runs apt-get itself; otherwise it prints the exact command.
# Usage: scripts/prereqs.sh [extra-package ...]
set -eu

PKGS="liblcm-dev liblcm-bin libcmocka-dev gcc-arm-none-eabi libnewlib-arm-none-eabi
qemu-system-arm valgrind gnuplot-nox make gcc iproute2
clang libclang-rt-14-dev cppcheck"
PKGS="$PKGS $*"

missing=""
for p in $PKGS; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done

[ -z "$missing" ] && exit 0

echo "selfcal: missing Debian packages:$missing" >&2
if [ "$(id -u)" = "0" ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    # shellcheck disable=SC2086
    apt-get install -y -qq --no-install-recommends $missing >/dev/null
    echo "selfcal: installed:$missing" >&2
else
    echo "selfcal: run as root:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends$missing" >&2
    exit 1
fi

#!/bin/sh
# Installs the Debian packages nlmanip needs, only those missing. Runs as root with apt-get; as any
# other user it names the exact command to run instead, because a half-provisioned machine fails
# later with errors far from their cause.
set -eu

# chromium renders the meshcat view headless in the tests; tmux runs the TUI walkthrough
# (scripts/tui_walkthrough.py) in a real terminal
pkgs="libgl1 libegl1 libx11-6 libusb-1.0-0 wordnet-base wordnet-sense-index chromium tmux"
# A python3 that can already build a venv with pip (pyenv, a distro with ensurepip) does not need
# Debian's python3-venv; a fresh Debian's python3 does.
if ! python3 -c 'import ensurepip, venv' >/dev/null 2>&1; then
    pkgs="python3-venv $pkgs"
fi

if ! command -v dpkg-query >/dev/null 2>&1; then
    echo "setup: not a Debian/Ubuntu system; make sure these (or your distribution's equivalents) are installed: $pkgs" >&2
    exit 0
fi

missing=""
for p in $pkgs; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed"; then
        missing="$missing $p"
    fi
done
[ -z "$missing" ] && exit 0

if [ "$(id -u)" -eq 0 ]; then
    echo "setup: installing Debian packages:$missing"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    # shellcheck disable=SC2086
    apt-get install -y -qq --no-install-recommends $missing >/dev/null
else
    echo "setup: these Debian packages are missing:$missing" >&2
    echo "setup: install them with:  sudo apt-get update && sudo apt-get install -y$missing" >&2
    exit 1
fi

#!/usr/bin/env bash
# Install what studio needs on a fresh Debian machine (Python >= 3.11): the Qt/xcb and Xvfb
# libraries from Debian, and a virtual environment in .venv with studio and the extras asked for.
# Usage: bash scripts/setup.sh [EXTRA]   (EXTRA: test, bench, ...)
set -euo pipefail
cd "$(dirname "$0")/.."
apt_packages="python3-venv xvfb xauth libxcb-cursor0 libxcb-icccm4 libxcb-keysyms1 libxkbcommon-x11-0 libegl1 libgl1 libgl1-mesa-dri"
[ "${1:-}" = test ] && apt_packages="$apt_packages blender"  # the tests open exported takes in Blender
missing=""
for p in $apt_packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "${missing// /}" ]; then
  as_root=$([ "$(id -u)" -eq 0 ] && echo "" || echo "sudo")
  $as_root apt-get update -q
  DEBIAN_FRONTEND=noninteractive $as_root apt-get install -y -q $missing
fi
[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
# before its rename the distribution was called "studio": drop that editable install of this checkout
.venv/bin/python -m pip show -q studio >/dev/null 2>&1 && .venv/bin/python -m pip uninstall -q -y studio
spec="."
[ $# -gt 0 ] && spec=".[$1]"
.venv/bin/python -m pip install -q -e "$spec"

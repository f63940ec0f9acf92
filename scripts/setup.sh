#!/usr/bin/env bash
# Installs every Debian package that building, testing and running Clutter needs. Idempotent and
# non-interactive; run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libembree-dev libode-dev libga-dev
  pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-dev
  python3-distributed
  googletest libgtest-dev libbenchmark-dev nlohmann-json3-dev libqhull-dev
  clang-format flake8
  blender
  xvfb xdotool
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"

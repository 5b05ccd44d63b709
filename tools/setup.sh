#!/usr/bin/env bash
# Install, from Debian's packages, only what MaxQ needs and this machine lacks.
# Idempotent: a second run installs nothing. Needs root (or sudo) only when something is missing.
set -euo pipefail

PKGS=(
  # build
  cmake ninja-build g++ pkg-config
  # engine core
  libeigen3-dev libsundials-dev
  # GUI and tests: Qt 6 (QtTest is part of qt6-base-dev) + QCustomPlot (Qt6 build), fonts, headless X for screenshots
  qt6-base-dev qt6-svg-dev libqcustomplot-dev libqcustomplot2.1-qt6 libgl-dev libglx-dev libxkbcommon-dev
  fonts-dejavu-core xvfb xauth x11-utils imagemagick
  # sanitizer build and fuzzing (tools/run-sanitized.sh, tools/fuzz.sh): clang with libFuzzer
  clang-14 libclang-rt-14-dev
  # the formatting check of test_core_hygiene
  clang-format-14
  # the independent oracle
  octave octave-control
  # packaging and its install test (cpack -G DEB, dpkg-shlibdeps, lintian, validators)
  dpkg-dev lintian desktop-file-utils appstream libxml2-utils shared-mime-info man-db
)

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PKGS[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
  -o DPkg::Lock::Timeout=300 "${missing[@]}"
echo "setup: done"

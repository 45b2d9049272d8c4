#!/usr/bin/env bash
# Installs every Debian package SLOPER4D Studio needs to build, run and test.
# Idempotent: when everything is present it only checks (a second or two).
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git clang clang-format libclang-rt-14-dev ccache
  # libraries
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev libgl-dev
  libvtk9-dev libpcl-dev libopencv-dev libeigen3-dev libceres-dev
  libavformat-dev libavcodec-dev libswscale-dev libavutil-dev
  libsqlite3-dev zlib1g-dev nlohmann-json3-dev libyaml-cpp-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth x11-apps imagemagick libgl1-mesa-dri mesa-utils xdotool liblsan0
  python3 python3-numpy ffmpeg
  # packaging checks
  desktop-file-utils appstream dpkg-dev file
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/sloper4d-setup-apt.log 2>&1 || {
  echo "setup: apt-get install failed; last lines of /tmp/sloper4d-setup-apt.log:" >&2
  tail -n 30 /tmp/sloper4d-setup-apt.log >&2
  exit 1
}
echo "setup: done"

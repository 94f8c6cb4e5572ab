#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the Debian 12 packages kdtrav needs. Usage: scripts/install_deps.sh run|verify|test
#   run:    what building the library and the `kdtrav` tool needs (Embree for --peer, zlib
#           for its PNG images)
#   verify: run, plus the exact oracle of `kdtrav verify` (CGAL, Boost, GMP, MPFR)
#   test:   everything the test suite uses: GoogleTest, CGAL, Boost, RapidCheck, clang-14
#           with libFuzzer, the arm-none-eabi toolchain and QEMU for the firmware check,
#           pkg-config for the package check (scripts/check_consumers.sh)
set -euo pipefail
kind=${1:-test}
run_pkgs=(cmake ninja-build g++ libembree-dev zlib1g-dev)
verify_pkgs=("${run_pkgs[@]}" libcgal-dev libboost-dev libgmp-dev libmpfr-dev)
test_pkgs=("${verify_pkgs[@]}" libgtest-dev librapidcheck-dev pkg-config
           clang-14 libclang-rt-14-dev gcc-arm-none-eabi libnewlib-arm-none-eabi
           libstdc++-arm-none-eabi-newlib qemu-system-arm python3)
case "$kind" in
  run) pkgs=("${run_pkgs[@]}") ;;
  verify) pkgs=("${verify_pkgs[@]}") ;;
  test) pkgs=("${test_pkgs[@]}") ;;
  *) echo "usage: $0 run|verify|test" >&2; exit 2 ;;
esac
sudo=""
[ "$(id -u)" = 0 ] || sudo=sudo
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The main job: installs what is needed, builds kdtrav, and runs `kdtrav` on the built-in
# default scene: build statistics, rays per second, and the render kdtrav.png.
# It installs only what the tool needs. `kdtrav verify` also needs the exact oracle
# (CGAL, Boost), which this build includes when they are installed: run
# `scripts/install_deps.sh verify` first (or later, then this script again); without
# them `kdtrav verify` prints that command.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh run
cmake --preset release -DKDTRAV_TESTS=OFF >/dev/null
cmake --build --preset release --target kdtrav_tool
./build/kdtrav "$@"

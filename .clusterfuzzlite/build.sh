#!/bin/bash -eu
# SPDX-License-Identifier: Apache-2.0
# ClusterFuzzLite's build step for kdtrav: the checkout's fuzz/build.sh does the work.
"$SRC/kdtrav/fuzz/build.sh"

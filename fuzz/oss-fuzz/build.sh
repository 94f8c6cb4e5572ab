#!/bin/bash -eu
# SPDX-License-Identifier: Apache-2.0
# OSS-Fuzz's build step for kdtrav: the checkout's fuzz/build.sh does the work with the
# environment OSS-Fuzz sets ($CXX $CXXFLAGS $LIB_FUZZING_ENGINE $OUT $SRC $WORK $SANITIZER).
"$SRC/kdtrav/fuzz/build.sh"

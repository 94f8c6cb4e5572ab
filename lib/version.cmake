# SPDX-License-Identifier: Apache-2.0
# The library's version, written once. The top-level CMakeLists.txt passes it to
# project(), and lib/CMakeLists.txt generates kdtrav/version.hpp from it, also when lib/
# is added on its own (firmware/, or a firmware project that copies lib/).
set(KDTRAV_VERSION 0.2.0)

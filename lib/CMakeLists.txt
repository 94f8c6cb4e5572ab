# SPDX-License-Identifier: Apache-2.0
add_library(kdtrav STATIC
  src/augmented_nodes.cpp
  src/binned.cpp
  src/build.cpp
  src/c_api.cpp
  src/clip.cpp
  src/event_sweep.cpp
  src/image.cpp
  src/leaf_blocks.cpp
  src/rope_trees.cpp
  src/ropes.cpp
  src/tree.cpp
  src/treelets.cpp
)
# The name consumers link, the same under add_subdirectory and find_package.
add_library(kdtrav::kdtrav ALIAS kdtrav)

# kdtrav/version.hpp, generated into the build tree. This file is also added on its own
# (firmware/ does), so the version comes from lib/version.cmake, not from project().
include(${CMAKE_CURRENT_LIST_DIR}/version.cmake)
string(REPLACE "." ";" _kdtrav_version_parts ${KDTRAV_VERSION})
list(GET _kdtrav_version_parts 0 KDTRAV_VERSION_MAJOR)
list(GET _kdtrav_version_parts 1 KDTRAV_VERSION_MINOR)
list(GET _kdtrav_version_parts 2 KDTRAV_VERSION_PATCH)
set(KDTRAV_GENERATED_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)
configure_file(version.hpp.in ${KDTRAV_GENERATED_INCLUDE_DIR}/kdtrav/version.hpp @ONLY)
set_property(TARGET kdtrav PROPERTY KDTRAV_VERSION_HEADER ${KDTRAV_GENERATED_INCLUDE_DIR}/kdtrav/version.hpp)

# The installed include directory is added by install(TARGETS ... INCLUDES DESTINATION)
# (cmake/install.cmake).
target_include_directories(kdtrav PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${KDTRAV_GENERATED_INCLUDE_DIR}>)
target_compile_features(kdtrav PUBLIC cxx_std_20)
# -ffp-contract=off is public: the traversal is header code compiled into its users,
# and it must round the same way there. Both flags are exported with the installed
# target and written into kdtrav.pc.
target_compile_options(kdtrav
  PUBLIC -ffp-contract=off -fno-math-errno
  PRIVATE -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror -Wconversion -Wno-sign-conversion)

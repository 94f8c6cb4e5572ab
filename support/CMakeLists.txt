# SPDX-License-Identifier: Apache-2.0
# Host-side support shared by the tool, tests, verifier, fuzzers and bench. The
# standard library is allowed here; it is never linked into firmware.
add_library(kdtrav_support STATIC
  camera.cpp
  default_scene.cpp
  image.cpp
  mesh_io.cpp
  progress.cpp
  ray_file.cpp
  scene.cpp
  tree_image.cpp
)
target_include_directories(kdtrav_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kdtrav_support PUBLIC kdtrav)
# zlib deflates the PNG writer's pixels (image.cpp); Debian's zlib1g-dev.
find_package(ZLIB REQUIRED)
target_link_libraries(kdtrav_support PRIVATE ZLIB::ZLIB)
target_compile_options(kdtrav_support PRIVATE -Wall -Wextra -Werror)

# The test kit (testkit/): scenes, rays, references and trees for tests/, verify/,
# fuzz/, tools/ and bench/. Host only, like everything here.
add_subdirectory(testkit)

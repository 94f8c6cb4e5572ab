# SPDX-License-Identifier: Apache-2.0
# Programs and scripts that produce docs/results.md. They drive the `kdtrav` tool and
# use the library; the tool never uses bench/ (its Embree peer is in tools/peer/).
# Added from the top-level CMakeLists.txt with KDTRAV_TOOLS.

# docs/results.md, section 2: short-stack steps vs the unlimited stack for N = 1..8, as
# markdown and CSV (plot_short_stack.sh draws docs/short_stack.png from the CSV).
add_executable(short_stack_sweep short_stack_sweep.cpp)
target_link_libraries(short_stack_sweep PRIVATE kdtrav_support)
target_compile_options(short_stack_sweep PRIVATE -Wall -Wextra -Werror)

# docs/robustness.md, section 7: the share of triangle tests that take the exact path on
# a mesh, the default scene and the firmware's target scene.
add_executable(exact_share exact_share.cpp)
target_link_libraries(exact_share PRIVATE kdtrav_testkit kdtrav_support)
target_include_directories(exact_share PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
target_compile_options(exact_share PRIVATE -Wall -Wextra -Werror)

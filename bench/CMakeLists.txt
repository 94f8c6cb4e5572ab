# SPDX-License-Identifier: Apache-2.0
# Programs and scripts that produce docs/results.md. They drive the `kdtrav` tool and
# use the library; the tool never uses bench/ (its Embree peer is in tools/peer/).
# Added from the top-level CMakeLists.txt with KDTRAV_TOOLS.

# docs/results.md, section 2: short-stack steps vs the unlimited stack for N = 1..8, as
# markdown and CSV (plot_short_stack.sh draws docs/short_stack.png from the CSV).
add_executable(short_stack_sweep short_stack_sweep.cpp)
target_link_libraries(short_stack_sweep PRIVATE kdtrav_support)
target_compile_options(short_stack_sweep PRIVATE -Wall -Wextra -Werror)

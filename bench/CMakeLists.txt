# Peers for `kdtrav bench`: Embree 3 (optional, a performance baseline only; TOOLCHAIN.md
# section 1). Without Embree the peer library still builds and reports "built without
# Embree", so the tool does not depend on it being installed.
find_package(embree 3 QUIET)

add_library(kdtrav_embree_peer STATIC embree_peer.cpp)
target_include_directories(kdtrav_embree_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kdtrav_embree_peer PUBLIC kdtrav)
target_compile_options(kdtrav_embree_peer PRIVATE -Wall -Wextra -Werror)
if(embree_FOUND)
  message(STATUS "kdtrav bench: Embree ${embree_VERSION} found, --peer embree enabled")
  target_link_libraries(kdtrav_embree_peer PRIVATE embree)
  target_compile_definitions(kdtrav_embree_peer PRIVATE KDTRAV_HAVE_EMBREE=1)
else()
  message(STATUS "kdtrav bench: Embree 3 not found, --peer embree disabled")
endif()

# docs/results.md, section 2: short-stack steps vs the unlimited stack for N = 1..8, as
# markdown and CSV (plot_short_stack.sh draws docs/short_stack.png from the CSV).
add_executable(short_stack_sweep short_stack_sweep.cpp)
target_link_libraries(short_stack_sweep PRIVATE kdtrav_support)
target_compile_options(short_stack_sweep PRIVATE -Wall -Wextra -Werror)

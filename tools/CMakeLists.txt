# The `kdtrav` command-line tool (host only; the standard library is allowed here).
#
# One file per subcommand (cmd_*.cpp, picked up by the glob, so a new command is a new
# file plus one row of the table in main.cpp), and helpers shared by several commands.

# The Embree peer of `kdtrav bench --peer embree` lives in bench/. The top-level
# CMakeLists.txt does not add bench/, so it is added from here (guarded, in case it is
# added at the top level later).
if(NOT TARGET kdtrav_embree_peer)
  add_subdirectory(${PROJECT_SOURCE_DIR}/bench ${PROJECT_BINARY_DIR}/bench)
endif()

# The target is kdtrav_tool because `kdtrav` is the library's target name; the binary
# is still called kdtrav.
file(GLOB KDTRAV_TOOL_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(kdtrav_tool
  main.cpp
  args.cpp
  camera.cpp
  mesh_input.cpp
  ray_gen.cpp
  render.cpp
  report.cpp
  table.cpp
  tracing.cpp
  ${KDTRAV_TOOL_COMMANDS}
)
target_include_directories(kdtrav_tool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)  # `kdtrav verify --threads`
target_link_libraries(kdtrav_tool PRIVATE kdtrav_support kdtrav_embree_peer Threads::Threads)
target_compile_options(kdtrav_tool PRIVATE -Wall -Wextra -Werror)
# `build/kdtrav`, not `build/tools/kdtrav`.
set_target_properties(kdtrav_tool PROPERTIES OUTPUT_NAME kdtrav RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
include(${PROJECT_SOURCE_DIR}/verify/tool.cmake OPTIONAL)  # `kdtrav verify` links the exact oracle

# tests/test_tool.cpp runs the binary. tests/ is added after tools/, so the hookup is
# deferred to the end of the top-level directory, when the test target exists.
function(kdtrav_hook_up_tool_test)
  if(TARGET test_tool)
    add_dependencies(test_tool kdtrav_tool)
    target_compile_definitions(test_tool PRIVATE KDTRAV_TOOL_PATH="$<TARGET_FILE:kdtrav_tool>")
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL kdtrav_hook_up_tool_test)

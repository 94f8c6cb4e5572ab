# SPDX-License-Identifier: Apache-2.0
# The rangefinder example (docs/firmware.md): added by firmware/CMakeLists.txt in both
# halves. The host half builds rangefinder_host; the target half writes the scene and
# the scan's rays with it, exports the scene image as C source and traces the rays with
# the host's `kdtrav` tool, and links the firmware around the image.
enable_language(C)
set(rf_dir ${CMAKE_CURRENT_SOURCE_DIR})

if(NOT CMAKE_CROSSCOMPILING)
  add_executable(rangefinder_host ${rf_dir}/host.cpp ${rf_dir}/scan.c)
  target_include_directories(rangefinder_host PRIVATE ${rf_dir} ${KDTRAV_ROOT}/firmware)
  target_link_libraries(rangefinder_host PRIVATE kdtrav)
  target_compile_options(rangefinder_host PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${KDTRAV_FLAGS}>)
  set_target_properties(rangefinder_host PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  return()
endif()

# The host's `kdtrav` tool: given (-DKDTRAV_TOOL=path), or built here from this checkout
# with the host compiler, as an external project of the top-level project that builds
# the tool and nothing else.
set(KDTRAV_TOOL "" CACHE FILEPATH "A built kdtrav tool for the rangefinder's export and trace (empty: build one)")
if(KDTRAV_TOOL)
  set(tool ${KDTRAV_TOOL})
  set(tool_target)
else()
  set(tool ${CMAKE_BINARY_DIR}/tool/kdtrav)
  set(tool_target kdtrav_fw_tool)
  ExternalProject_Add(kdtrav_fw_tool
    SOURCE_DIR ${KDTRAV_ROOT}
    BINARY_DIR ${CMAKE_BINARY_DIR}/tool
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${KDTRAV_HOST_CXX} -DCMAKE_BUILD_TYPE=Release -DKDTRAV_TESTS=OFF
               -DKDTRAV_VERIFY=OFF -DKDTRAV_INSTALL=OFF -DKDTRAV_TOOLS=ON
    BUILD_COMMAND ${CMAKE_COMMAND} --build <BINARY_DIR> --target kdtrav_tool
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    BUILD_BYPRODUCTS ${tool})
endif()

set(rf_gen ${CMAKE_BINARY_DIR}/rangefinder)
set(rf_host ${CMAKE_BINARY_DIR}/host/rangefinder_host)
add_custom_command(
  OUTPUT ${rf_gen}/scene.stl ${rf_gen}/rays.bin
  COMMAND ${CMAKE_COMMAND} -E make_directory ${rf_gen}
  COMMAND ${rf_host} scene ${rf_gen}/scene.stl
  COMMAND ${rf_host} rays ${rf_gen}/rays.bin
  DEPENDS kdtrav_fw_host ${rf_host}
  COMMENT "rangefinder: the scene (binary STL) and the scan's rays (ray file)")
add_custom_command(
  OUTPUT ${rf_gen}/scene.kdt ${rf_gen}/rangefinder_scene_image.c ${rf_gen}/rangefinder_scene_image.h
  COMMAND ${tool} export ${rf_gen}/scene.stl -o ${rf_gen}/scene.kdt
          --c-source ${rf_gen}/rangefinder_scene_image.c --symbol rf_scene_image
  DEPENDS ${tool_target} ${tool} ${rf_gen}/scene.stl
  COMMENT "rangefinder: kdtrav export --c-source (the image the firmware keeps in flash)")
add_custom_command(
  OUTPUT ${rf_gen}/hits.bin ${rf_gen}/rangefinder_expected.h
  COMMAND ${tool} trace ${rf_gen}/scene.kdt --rays ${rf_gen}/rays.bin --out ${rf_gen}/hits.bin
  COMMAND ${rf_host} expect ${rf_gen}/hits.bin ${rf_gen}/rangefinder_expected.h
  DEPENDS ${tool_target} ${tool} ${rf_host} ${rf_gen}/scene.kdt ${rf_gen}/rays.bin
  COMMENT "rangefinder: the host's kdtrav trace of the scan, and its digest")

add_executable(rangefinder ${rf_dir}/rangefinder.c ${rf_dir}/scan.c ${KDTRAV_ROOT}/firmware/icount.c
               ${rf_gen}/rangefinder_scene_image.c ${rf_gen}/rangefinder_expected.h)
target_include_directories(rangefinder PRIVATE ${rf_dir} ${rf_gen})
target_link_libraries(rangefinder PRIVATE kdtrav)
# The example's own C is strict C99; the generated image source is the tool's.
set_source_files_properties(${rf_dir}/rangefinder.c ${rf_dir}/scan.c PROPERTIES
                            COMPILE_OPTIONS "-std=c99;-Wall;-Wextra;-Werror;-pedantic")
kdtrav_firmware_image(rangefinder)

add_test(NAME rangefinder COMMAND ${KDTRAV_QEMU_ICOUNT} $<TARGET_FILE:rangefinder>)
set_tests_properties(rangefinder PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "ranges digest 0x[0-9a-f]+ == host")

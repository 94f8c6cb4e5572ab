# SPDX-License-Identifier: Apache-2.0
# What both consumer projects do once kdtrav::kdtrav exists, however they got it: check
# that the rounding flags come with the target (the header code is compiled here, so
# without them results would not be the same bits), then build the one source file.
get_target_property(kdtrav_options kdtrav::kdtrav INTERFACE_COMPILE_OPTIONS)
foreach(flag -ffp-contract=off -fno-math-errno)
  if(NOT flag IN_LIST kdtrav_options)
    message(FATAL_ERROR "kdtrav::kdtrav does not carry ${flag} (INTERFACE_COMPILE_OPTIONS: ${kdtrav_options})")
  endif()
endforeach()

add_executable(consumer ${KDTRAV_CONSUMER_SOURCE})
target_link_libraries(consumer PRIVATE kdtrav::kdtrav)

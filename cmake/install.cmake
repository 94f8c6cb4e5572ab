# SPDX-License-Identifier: Apache-2.0
# `cmake --install`: the public headers, the static library, the CMake package
# (kdtravConfig.cmake, kdtravConfigVersion.cmake, the exported target kdtrav::kdtrav) and
# kdtrav.pc. Included from the top-level CMakeLists.txt when KDTRAV_INSTALL is on.
# scripts/check_consumers.sh (ctest: package_consumers) installs to a temporary prefix
# and builds programs against the result.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(KDTRAV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/kdtrav
    CACHE STRING "Where kdtravConfig.cmake is installed, relative to the prefix")
set(KDTRAV_INSTALL_PKGCONFIGDIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig
    CACHE STRING "Where kdtrav.pc is installed, relative to the prefix")

# Headers: the whole directory, so subfolders (variants/, and any later one) come along;
# only *.hpp (the source tree has nothing else there, and nothing else may ship).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/include/kdtrav
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
get_target_property(_kdtrav_version_header kdtrav KDTRAV_VERSION_HEADER)
install(FILES ${_kdtrav_version_header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kdtrav)

# The library and its usage requirements: C++20 and the PUBLIC -ffp-contract=off
# -fno-math-errno travel with the exported target (lib/CMakeLists.txt says why).
install(TARGETS kdtrav EXPORT kdtravTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT kdtravTargets
        NAMESPACE kdtrav::
        FILE kdtravTargets.cmake
        DESTINATION ${KDTRAV_INSTALL_CMAKEDIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/kdtravConfig.cmake.in
  ${PROJECT_BINARY_DIR}/package/kdtravConfig.cmake
  INSTALL_DESTINATION ${KDTRAV_INSTALL_CMAKEDIR})
# SameMinorVersion: while the major version is 0 every minor release may change the API
# (semantic versioning gives 0.x no stability promise), so find_package(kdtrav 0.2)
# accepts 0.2.x only. SameMajorVersion would let a 0.2 request take 0.3 or 0.9. Switch
# to SameMajorVersion at 1.0.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/kdtravConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/kdtravConfig.cmake
              ${PROJECT_BINARY_DIR}/package/kdtravConfigVersion.cmake
        DESTINATION ${KDTRAV_INSTALL_CMAKEDIR})

# kdtrav.pc. Relocatable: the prefix is found from the file's own place (${pcfiledir}),
# so `cmake --install --prefix DIR` works whatever CMAKE_INSTALL_PREFIX was at configure
# time. Cflags carry the target's PUBLIC compile options, read from it so the two agree.
# The C++ standard is left to the user (-std=c++20 or later).
if(IS_ABSOLUTE ${KDTRAV_INSTALL_PKGCONFIGDIR})
  set(KDTRAV_PC_PREFIX ${CMAKE_INSTALL_PREFIX})
else()
  file(RELATIVE_PATH _kdtrav_pc_up /${KDTRAV_INSTALL_PKGCONFIGDIR} /)
  string(REGEX REPLACE "/$" "" _kdtrav_pc_up "${_kdtrav_pc_up}")
  set(KDTRAV_PC_PREFIX "\${pcfiledir}/${_kdtrav_pc_up}")
endif()
foreach(_dir INCLUDEDIR LIBDIR)
  if(IS_ABSOLUTE ${CMAKE_INSTALL_${_dir}})
    set(KDTRAV_PC_${_dir} ${CMAKE_INSTALL_${_dir}})
  else()
    set(KDTRAV_PC_${_dir} "\${prefix}/${CMAKE_INSTALL_${_dir}}")
  endif()
endforeach()
get_target_property(_kdtrav_public_options kdtrav INTERFACE_COMPILE_OPTIONS)
list(JOIN _kdtrav_public_options " " KDTRAV_PC_CFLAGS)
configure_file(${CMAKE_CURRENT_LIST_DIR}/kdtrav.pc.in ${PROJECT_BINARY_DIR}/package/kdtrav.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/package/kdtrav.pc DESTINATION ${KDTRAV_INSTALL_PKGCONFIGDIR})

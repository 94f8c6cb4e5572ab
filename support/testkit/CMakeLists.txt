# SPDX-License-Identifier: Apache-2.0
# The test kit: the one implementation of the helpers every test-like program needs,
# so that tests/, verify/, fuzz/, tools/ and bench/ call them instead of retyping them:
# the deterministic Rng, scenes, ray sets (hazards, primary, uniform, malformed), the
# brute-force reference, reproducer text, test trees (built and hand-made), a visit log,
# and the deliberately broken variants (the teeth). Host only: the standard library is
# allowed, and nothing here is ever linked into firmware. Headers are included as
# "testkit/<name>.hpp" (the include directory is support/).
add_library(kdtrav_testkit STATIC
  describe.cpp
  rays.cpp
  reference.cpp
  scenes.cpp
  trees.cpp
)
target_link_libraries(kdtrav_testkit PUBLIC kdtrav_support kdtrav)
target_compile_options(kdtrav_testkit PRIVATE -Wall -Wextra -Werror)

# The registry as GoogleTest typed-test parameters (variant_types.hpp), for the typed
# suites of tests/ and verify/: header only, and only where GoogleTest is.
if(KDTRAV_TESTS)
  find_package(GTest REQUIRED)
  add_library(kdtrav_testkit_gtest INTERFACE)
  target_link_libraries(kdtrav_testkit_gtest INTERFACE kdtrav_testkit GTest::gtest)
endif()

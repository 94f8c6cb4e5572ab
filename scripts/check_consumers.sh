#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The package check (ctest: package_consumers): kdtrav as a program outside it sees it.
#
#   scripts/check_consumers.sh BUILD_DIR
#
#   1. `cmake --install BUILD_DIR --prefix TMP`: the headers (version.hpp included), the
#      library, kdtravConfig.cmake + kdtravConfigVersion.cmake, kdtrav.pc, nothing else;
#   2. tests/consumers/find_package against TMP: find_package(kdtrav 0.MINOR), builds and
#      runs; and a request for another minor version must be refused (SameMinorVersion);
#   3. tests/consumers/add_subdirectory on this source tree: builds and runs, and neither
#      GoogleTest, CGAL, Boost, RapidCheck nor Embree is looked for, no test registered;
#   4. pkg-config --cflags --libs kdtrav with PKG_CONFIG_PATH=TMP/...: the flags, and the
#      consumer compiled and run with them.
# Every consumer program must exit 0 and print the line below (with the version in
# lib/version.cmake). The consumers use the compiler, flags and build type of BUILD_DIR.
# Exits non-zero on any failure; KDTRAV_KEEP=1 keeps TMP.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
[ $# -eq 1 ] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
build=$(cd "$1" && pwd)

cache_value() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt" | head -1; }
[ -f "$build/CMakeCache.txt" ] || { echo "check_consumers: $build is not a configured build directory" >&2; exit 2; }
cxx=$(cache_value CMAKE_CXX_COMPILER)
cxx_flags=$(cache_value CMAKE_CXX_FLAGS)
build_type=$(cache_value CMAKE_BUILD_TYPE)
build_type=${build_type:-Release}
version=$(sed -n 's/^set(KDTRAV_VERSION \([0-9.]*\))$/\1/p' "$root/lib/version.cmake")
[ -n "$version" ] || { echo "check_consumers: no version in lib/version.cmake" >&2; exit 2; }
major_minor=${version%.*}
# The consumers' one source file, and what its output must contain.
source_file=${KDTRAV_CONSUMER_SOURCE:-$root/tests/consumers/main.cpp}
expect=${KDTRAV_CONSUMER_EXPECT:-"kdtrav $version: built a tree over 2 triangles"}
if command -v ninja >/dev/null 2>&1; then generator=Ninja; else generator="Unix Makefiles"; fi
consumer_args=(-G "$generator" -DCMAKE_BUILD_TYPE="$build_type" -DCMAKE_CXX_COMPILER="$cxx"
               -DCMAKE_CXX_FLAGS="$cxx_flags" -DKDTRAV_CONSUMER_SOURCE="$source_file"
               -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)

tmp=$(mktemp -d "${TMPDIR:-/tmp}/kdtrav-consumers.XXXXXX")
if [ "${KDTRAV_KEEP:-0}" = 1 ]; then echo "check_consumers: keeping $tmp"; else trap 'rm -rf "$tmp"' EXIT; fi
prefix=$tmp/prefix
failed=0
fail() { echo "FAIL  $*"; failed=1; }
pass() { echo "PASS  $*"; }
run_logged() {  # run_logged LOG COMMAND...: quiet unless it fails
  local log=$1; shift
  if "$@" >"$log" 2>&1; then return 0; fi
  echo "---- $* failed:"; tail -30 "$log"; return 1
}
run_consumer() {  # run_consumer WHAT EXECUTABLE: exit 0 and the expected line
  local out st=0
  out=$("$2" 2>&1) || st=$?
  if [ $st -eq 0 ] && [[ "$out" == *"$expect"* ]]; then pass "$1: $(printf '%s' "$out" | grep -F -m1 "$expect")"
  else fail "$1: exit $st, printed '$out', expected '$expect'"; fi
}

# ---- 1. install ---------------------------------------------------------------------------
if run_logged "$tmp/install.log" cmake --install "$build" --prefix "$prefix"; then
  pkgconfig_dir=$(dirname "$(find "$prefix" -name kdtrav.pc | head -1)")
  cmake_dir=$(dirname "$(find "$prefix" -name kdtravConfig.cmake | head -1)")
  missing=
  for f in include/kdtrav/version.hpp include/kdtrav/kdtrav.hpp include/kdtrav/build.hpp; do
    [ -f "$prefix/$f" ] || missing="$missing $f"
  done
  [ -n "$(find "$prefix/include/kdtrav" -mindepth 2 -name '*.hpp' | head -1)" ] || missing="$missing include/kdtrav/*/*.hpp"
  [ -n "$(find "$prefix" -name libkdtrav.a | head -1)" ] || missing="$missing libkdtrav.a"
  for f in kdtravConfig.cmake kdtravConfigVersion.cmake kdtravTargets.cmake; do
    [ -f "$cmake_dir/$f" ] || missing="$missing $f"
  done
  [ -f "$pkgconfig_dir/kdtrav.pc" ] || missing="$missing kdtrav.pc"
  # Nothing but the library's own files: no tool, no support, test or verify pieces.
  extra=$(cd "$prefix" && find . -type f | grep -vE '^\./include/kdtrav/.*\.hpp$|/libkdtrav\.a$|/cmake/kdtrav/kdtrav[A-Za-z-]*\.cmake$|/pkgconfig/kdtrav\.pc$' || true)
  if [ -n "$missing" ]; then fail "install: missing$missing"
  elif [ -n "$extra" ]; then fail "install: unexpected files: $(echo $extra)"
  else pass "install: $(cd "$prefix" && find . -type f | wc -l) files in $prefix"; fi
else
  fail "install: cmake --install $build failed"
  pkgconfig_dir=$prefix/lib/pkgconfig
fi

# ---- 2. find_package ----------------------------------------------------------------------
fp=$tmp/find_package
if run_logged "$tmp/fp-configure.log" cmake -S "$root/tests/consumers/find_package" -B "$fp" "${consumer_args[@]}" \
     -DCMAKE_PREFIX_PATH="$prefix" -DKDTRAV_CONSUMER_REQUIRE="$major_minor" \
   && run_logged "$tmp/fp-build.log" cmake --build "$fp"; then
  found_at=$(sed -n 's/^kdtrav_DIR:[A-Z]*=//p' "$fp/CMakeCache.txt")
  if [[ "$found_at" != "$prefix"/* ]]; then fail "find_package: found kdtrav at $found_at, not in $prefix"
  else run_consumer "find_package(kdtrav $major_minor)" "$fp/consumer"; fi
else
  fail "find_package(kdtrav $major_minor): configure or build failed"
fi
# SameMinorVersion: another minor version is refused, and so is the next major.
IFS=. read -r v_major v_minor _ <<<"$version"
for other in "$v_major.$((v_minor + 1))" "$((v_major + 1)).$v_minor"; do
  if cmake -S "$root/tests/consumers/find_package" -B "$tmp/fp-$other" "${consumer_args[@]}" \
       -DCMAKE_PREFIX_PATH="$prefix" -DKDTRAV_CONSUMER_REQUIRE="$other" >"$tmp/fp-$other.log" 2>&1; then
    fail "find_package(kdtrav $other) accepted version $version"
  elif grep -q "not compatible\|no suitable\|requested version \"$other\"" "$tmp/fp-$other.log"; then
    pass "find_package(kdtrav $other) refuses $version"
  else
    fail "find_package(kdtrav $other) failed for another reason:"; tail -15 "$tmp/fp-$other.log"
  fi
done
if [ $v_minor -gt 0 ]; then  # e.g. 0.1 must not accept 0.2 either
  other="$v_major.$((v_minor - 1))"
  if cmake -S "$root/tests/consumers/find_package" -B "$tmp/fp-$other" "${consumer_args[@]}" \
       -DCMAKE_PREFIX_PATH="$prefix" -DKDTRAV_CONSUMER_REQUIRE="$other" >"$tmp/fp-$other.log" 2>&1; then
    fail "find_package(kdtrav $other) accepted version $version"
  else
    pass "find_package(kdtrav $other) refuses $version"
  fi
fi

# ---- 3. add_subdirectory ------------------------------------------------------------------
# What was configured is checked before the build: a consumer must not even look for them.
as=$tmp/add_subdirectory
if run_logged "$tmp/as-configure.log" cmake -S "$root/tests/consumers/add_subdirectory" -B "$as" "${consumer_args[@]}" \
     -DKDTRAV_SOURCE_DIR="$root"; then
  looked_for=$(grep -oE '^(GTest|CGAL|Boost|rapidcheck|embree)_DIR:' "$as/CMakeCache.txt" | tr -d : | tr '\n' ' ' || true)
  options=$(grep -E '^KDTRAV_(TESTS|TOOLS|VERIFY|FUZZ|INSTALL):BOOL=' "$as/CMakeCache.txt" | tr '\n' ' ')
  tests=$(find "$as" -name CTestTestfile.cmake -exec grep -l 'add_test' {} + 2>/dev/null || true)
  if [ -n "$looked_for" ]; then fail "add_subdirectory: configured test or tool dependencies: $looked_for"
  elif grep -qE '^KDTRAV_(TESTS|TOOLS|VERIFY|FUZZ|INSTALL):BOOL=ON' "$as/CMakeCache.txt"; then
    fail "add_subdirectory: options on: $options"
  elif [ -n "$tests" ]; then fail "add_subdirectory: tests registered in $tests"
  elif subdirs=$(find "$as/kdtrav" -mindepth 1 -maxdepth 1 -type d ! -name CMakeFiles ! -name lib) && [ -n "$subdirs" ]; then
    fail "add_subdirectory: more than lib/ was added: $(echo $subdirs)"
  else
    pass "add_subdirectory: library only ($options)"
  fi
  if run_logged "$tmp/as-build.log" cmake --build "$as"; then
    run_consumer "add_subdirectory" "$as/consumer"
  else
    fail "add_subdirectory: build failed"
  fi
else
  fail "add_subdirectory: configure failed"
fi

# ---- 4. pkg-config ------------------------------------------------------------------------
if ! command -v pkg-config >/dev/null 2>&1; then
  fail "pkg-config: not installed (scripts/install_deps.sh test)"
elif flags=$(PKG_CONFIG_PATH=$pkgconfig_dir pkg-config --cflags --libs kdtrav 2>&1); then
  echo "      pkg-config --cflags --libs kdtrav: $flags"
  pc_version=$(PKG_CONFIG_PATH=$pkgconfig_dir pkg-config --modversion kdtrav)
  if [ "$pc_version" != "$version" ]; then fail "pkg-config: version $pc_version, expected $version"
  elif [[ " $flags " != *" -ffp-contract=off "* || " $flags " != *" -fno-math-errno "* ]]; then
    fail "pkg-config: Cflags lack -ffp-contract=off or -fno-math-errno"
  else
    # shellcheck disable=SC2086
    if run_logged "$tmp/pc-build.log" "$cxx" -std=c++20 $cxx_flags "$source_file" $flags -o "$tmp/pc-consumer"; then
      run_consumer "pkg-config $pc_version" "$tmp/pc-consumer"
    else
      fail "pkg-config: compiling the consumer with these flags failed"
    fi
  fi
else
  fail "pkg-config: $flags"
fi

if [ $failed -ne 0 ]; then echo "check_consumers: FAILED"; exit 1; fi
echo "check_consumers: all checks passed"

# SPDX-License-Identifier: Apache-2.0
# OSS-Fuzz project file for kdtrav: copy fuzz/oss-fuzz/ to projects/kdtrav/ of a checkout of
# google/oss-fuzz. homepage, main_repo and primary_contact are the maintainers' to fill in;
# kdtrav has no public address yet.
homepage: "https://example.org/kdtrav"
main_repo: "https://example.org/kdtrav.git"
primary_contact: "maintainer@example.org"
language: c++
fuzzing_engines:
  - libfuzzer
  - afl
  - honggfuzz
# memory builds fuzz_ply, fuzz_obj, fuzz_stl and fuzz_c_api only: the other harnesses link
# the exact oracle, whose GMP is not MemorySanitizer-instrumented (docs/verification.md).
sanitizers:
  - address
  - undefined
  - memory
architectures:
  - x86_64

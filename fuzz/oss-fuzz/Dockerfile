# SPDX-License-Identifier: Apache-2.0
# OSS-Fuzz build image for kdtrav (fuzz/oss-fuzz/build.sh runs in it).
FROM gcr.io/oss-fuzz-base/base-builder
# GMP, MPFR and zlib: their static archives are linked into the fuzzers (fuzz/build.sh).
RUN apt-get update && apt-get install -y --no-install-recommends libgmp-dev libmpfr-dev zlib1g-dev ninja-build xz-utils
# The exact oracle needs CGAL >= 5.5 and Boost >= 1.74, newer than the image's Ubuntu
# packages; both are used header-only, from $SRC (where coverage builds find sources).
RUN curl -sSL https://github.com/CGAL/cgal/releases/download/v5.5.1/CGAL-5.5.1-library.tar.xz | tar -xJ -C $SRC && \
    mv $SRC/CGAL-5.5.1 $SRC/cgal
RUN curl -sSL https://archives.boost.io/release/1.74.0/source/boost_1_74_0.tar.bz2 | tar -xj -C $SRC && \
    mv $SRC/boost_1_74_0 $SRC/boost
RUN git clone --depth 1 https://example.org/kdtrav.git $SRC/kdtrav
WORKDIR $SRC/kdtrav
COPY build.sh $SRC/

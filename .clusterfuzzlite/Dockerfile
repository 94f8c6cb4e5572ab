# SPDX-License-Identifier: Apache-2.0
# ClusterFuzzLite build image for kdtrav: as fuzz/oss-fuzz/Dockerfile, but the source is
# the checkout being tested, copied in, not cloned.
FROM gcr.io/oss-fuzz-base/base-builder
RUN apt-get update && apt-get install -y --no-install-recommends libgmp-dev libmpfr-dev zlib1g-dev ninja-build xz-utils
RUN curl -sSL https://github.com/CGAL/cgal/releases/download/v5.5.1/CGAL-5.5.1-library.tar.xz | tar -xJ -C $SRC && \
    mv $SRC/CGAL-5.5.1 $SRC/cgal
RUN curl -sSL https://archives.boost.io/release/1.74.0/source/boost_1_74_0.tar.bz2 | tar -xj -C $SRC && \
    mv $SRC/boost_1_74_0 $SRC/boost
COPY . $SRC/kdtrav
WORKDIR $SRC/kdtrav
COPY .clusterfuzzlite/build.sh $SRC/

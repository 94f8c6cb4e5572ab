#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The measurements behind docs/results.md: every registered variant on the Stanford
# dragon, the bunny and the default scene with primary and random rays, against Embree
# 3 in the same runs; build times (sweep, binned, Embree); the short-stack sweep of
# bench/short_stack_sweep.cpp and docs/short_stack.png (gnuplot, bench/plot_short_stack.sh);
# then markdown tables made from the JSON (`kdtrav bench --json`, `kdtrav info --json`)
# with node (bench/tables.js).
#
# Usage: bench/results.sh [STAGE...]     stages: machine rays info bench sweep buildtime ab tables
#                                        (default: all, in that order), and cachegrind (not in
#                                        the default list: about 9 minutes, then `tables` again)
#                                        and builddocs (splices the builder rows into docs/results.md)
# Environment:
#   BUILD   build directory with kdtrav and bench/short_stack_sweep (default <repo>/build-results)
#   OUT     where JSON, logs and tables go (default $BUILD/results)
#   MESHES  directory with dragon.ply and bunny.ply or bunny.obj (default /tmp/meshes;
#           scripts/fetch_meshes.sh /tmp/meshes)
#   REPEAT  timed runs per build and pass, medians reported (default 5)
#   PRIMARY primary image size (default 1024x1024); RANDOM_RAYS random ray count (default 1048576)
#   DRAGON_RANDOM_RAYS random rays for the dragon (default 524288: its random rays are the
#           slowest set by far, and the whole run should stay near 20 minutes on 2 cores)
#   COMMIT  what the binaries were built from, for machine.txt (default: git log -1 of the repo)
#   SCENES  which of "dragon bunny default" (default all three)
#   PNG     the sweep's figure (default <repo>/docs/short_stack.png)
# Each stage can be rerun alone (e.g. `bench/results.sh rays buildtime tables builddocs` after a builder
# change); `tables` reads whatever JSON is in $OUT.
# Needs: bash, node (tables), gnuplot with pngcairo (sweep; Debian gnuplot-nox), valgrind
# (cachegrind).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$repo/build-results}
OUT=${OUT:-$BUILD/results}
MESHES=${MESHES:-/tmp/meshes}
REPEAT=${REPEAT:-5}
PRIMARY=${PRIMARY:-1024x1024}
RANDOM_RAYS=${RANDOM_RAYS:-1048576}
DRAGON_RANDOM_RAYS=${DRAGON_RANDOM_RAYS:-524288}
COMMIT=${COMMIT:-$(git -C "$repo" log -1 --format=%h 2>/dev/null || echo unknown)}
PNG=${PNG:-$repo/docs/short_stack.png}
kdtrav=$BUILD/kdtrav
sweep=$BUILD/bench/short_stack_sweep
mkdir -p "$OUT"

read -r -a scenes <<<"${SCENES:-dragon bunny default}"
has_scene() { [[ " ${scenes[*]} " == *" $1 "* ]]; }

# Fails early, before a long stage, when a program the stage needs is missing.
need() {
    command -v "$1" >/dev/null || { echo "results.sh: $1 not found (needed by this stage): $2" >&2; exit 1; }
}
mesh_of() {
    case $1 in
        dragon) echo "$MESHES/dragon.ply" ;;
        bunny) [ -f "$MESHES/bunny.ply" ] && echo "$MESHES/bunny.ply" || echo "$MESHES/bunny.obj" ;;  # fetch_meshes.sh: .obj
        default) echo "@default" ;;
    esac
}

# Runs a command, logging it with the load average before and after to commands.log.
run() {
    local load0 load1 t0 t1
    load0=$(cut -d' ' -f1-3 /proc/loadavg)
    t0=$(date +%s)
    "$@"
    t1=$(date +%s)
    load1=$(cut -d' ' -f1-3 /proc/loadavg)
    printf '%s\t%ss\tload %s -> %s\t%s\n' "$(date -u +%FT%TZ)" $((t1 - t0)) "$load0" "$load1" "$*" \
        >>"$OUT/commands.log"
}

stage_machine() {
    {
        echo "date: $(date -u +%FT%TZ)"
        echo "nproc: $(nproc)"
        echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')"
        echo "cpu MHz: $(grep -m1 'cpu MHz' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')"
        echo "cache: $(grep -m1 'cache size' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')"
        echo "flags: $(grep -m1 '^flags' /proc/cpuinfo | grep -o -w -E 'avx2|avx512f|sse4_2|fma' | sort -u | tr '\n' ' ')"
        echo "memory: $(grep MemTotal /proc/meminfo | awk '{print $2 " kB"}')"
        echo "load: $(cat /proc/loadavg)"
        echo "compiler: $(grep -m1 CMAKE_CXX_COMPILER: "$BUILD/CMakeCache.txt" | cut -d= -f2) $(c++ --version | head -1)"
        echo "build type: $(grep -m1 CMAKE_BUILD_TYPE: "$BUILD/CMakeCache.txt" | cut -d= -f2)"
        echo "binaries built from: $COMMIT"
        echo "kdtrav binary: $(stat -c '%y' "$kdtrav")"
    } >"$OUT/machine.txt"
    cat "$OUT/machine.txt"
}

# Ray files shared by the bench and the sweep, so both see the very same rays. They are
# what `kdtrav bench --rays primary|random` generates itself (same camera, same seed).
stage_rays() {
    for s in "${scenes[@]}"; do
        run "$kdtrav" rays "$(mesh_of "$s")" --kind primary --size "$PRIMARY" -o "$OUT/$s-primary.rays"
        local n=$RANDOM_RAYS
        [ "$s" = dragon ] && n=$DRAGON_RANDOM_RAYS
        run "$kdtrav" rays "$(mesh_of "$s")" --kind random --count "$n" --seed 1 -o "$OUT/$s-random.rays"
    done
}

stage_info() {
    for s in "${scenes[@]}"; do run "$kdtrav" info "$(mesh_of "$s")" --json >"$OUT/info-$s.json" 2>"$OUT/info-$s.txt"; done
}

stage_bench() {
    for s in "${scenes[@]}"; do
        for r in primary random; do
            run "$kdtrav" bench "$(mesh_of "$s")" --rays "$OUT/$s-$r.rays" --variant all --peer embree \
                --repeat "$REPEAT" --json >"$OUT/bench-$s-$r.json" 2>"$OUT/bench-$s-$r.txt"
        done
    done
    # brute-force, which `--variant all` skips on inputs this large: the bunny, few rays.
    if has_scene bunny; then
        run "$kdtrav" rays "$(mesh_of bunny)" --kind primary --size 128x128 -o "$OUT/bunny-primary-small.rays"
        run "$kdtrav" bench "$(mesh_of bunny)" --rays "$OUT/bunny-primary-small.rays" --variant brute-force \
            --peer embree --repeat "$REPEAT" --json >"$OUT/brute-bunny-primary-small.json" \
            2>"$OUT/brute-bunny-primary-small.txt"
    fi
}

stage_sweep() {
    need gnuplot "install it with 'apt-get install gnuplot-nox'"
    local args=()
    for s in "${scenes[@]}"; do
        args+=(--scene "$s" "$(mesh_of "$s")" --rays primary "$OUT/$s-primary.rays" --rays random "$OUT/$s-random.rays")
    done
    run "$sweep" --csv "$OUT/short_stack.csv" "${args[@]}" >"$OUT/short_stack.md" 2>"$OUT/short_stack.log"
    run "$repo/bench/plot_short_stack.sh" "$OUT/short_stack.csv" "$PNG"
    cat "$OUT/short_stack.md"
}

# The foundation rows: recursive-direction and Embree alone in one process (adjacent in
# time, unlike in the all-variant runs, where Embree runs last), and the build times of
# both SAH builders against Embree's. The sweep runs cover both ray sets, the binned
# runs the primary rays (the traversal of the binned tree). Rerun alone after a builder
# change: `bench/results.sh buildtime tables`.
stage_buildtime() {
    for s in "${scenes[@]}"; do
        for r in primary random; do
            run "$kdtrav" bench "$(mesh_of "$s")" --rays "$OUT/$s-$r.rays" --variant recursive-direction \
                --method sweep --peer embree --repeat "$REPEAT" --json >"$OUT/build-$s-sweep-$r.json" 2>"$OUT/build-$s-sweep-$r.txt"
        done
        run "$kdtrav" bench "$(mesh_of "$s")" --rays "$OUT/$s-primary.rays" --variant recursive-direction \
            --method binned --peer embree --repeat "$REPEAT" --json >"$OUT/build-$s-binned.json" 2>"$OUT/build-$s-binned.txt"
    done
    echo "$COMMIT" >"$OUT/build-commit.txt"
}

# Alternating single-variant processes, A B A B A B, for the speed ratios that matter
# most and that one all-variant run cannot settle: variants of identical work whose
# passes run minutes apart there. Each process times A (or B) alone; pair i is the i-th
# A run with the i-th B run, adjacent in time.
ab_pairs=("recursive-direction recursive-direction-2v" "branchless branchless-2v" "recursive-direction ropes"
    "recursive-direction branchless")
ab_sets=("default primary" "default random" "bunny primary")
AB_ROUNDS=${AB_ROUNDS:-3}
stage_ab() {
    for set in "${ab_sets[@]}"; do
        read -r s r <<<"$set"
        for pair in "${ab_pairs[@]}"; do
            read -r a b <<<"$pair"
            for ((i = 1; i <= AB_ROUNDS; i++)); do
                for v in "$a" "$b"; do
                    run "$kdtrav" bench "$(mesh_of "$s")" --rays "$OUT/$s-$r.rays" --variant "$v" --repeat 3 --json \
                        >"$OUT/ab-$s-$r-$a-$b-$v-$i.json" 2>/dev/null
                done
            done
        done
    done
}

# Simulated caches and branch predictor (valgrind cachegrind), since this virtual machine
# exposes no hardware counters: the default scene, 32768 rays of each kind, the variants
# whose speed section 4 explains. Cost of a variant = run with the rays minus run with one
# ray (same build, same prepare), so only the traversal remains. D1 as the host reports
# (48 KiB, 12-way); LL = the 1 MiB per-core L2 that /proc/cpuinfo reports (cachegrind
# models two levels; the shared L3 is not modelled, so "LL misses" are L2 misses).
cg_variants=(recursive-direction recursive-direction-2v recursive-origin recursive-havran branchless stack-spilling
    short-stack-pushdown sequential ropes rope-trees backtrack)
stage_cachegrind() {
    # shellcheck disable=SC2054 # the commas are valgrind's cache geometry, not array separators
    local cg=(valgrind --tool=cachegrind --cache-sim=yes --branch-sim=yes --D1=49152,12,64 --LL=1048576,16,64)
    run "$kdtrav" rays @default --kind primary --size 181x181 -o "$OUT/cg-primary.rays"
    run "$kdtrav" rays @default --kind random --count 32768 -o "$OUT/cg-random.rays"
    run "$kdtrav" rays @default --kind random --count 1 -o "$OUT/cg-one.rays"
    for v in "${cg_variants[@]}"; do
        for r in one primary random; do
            run "${cg[@]}" --cachegrind-out-file="$OUT/cg-$v-$r.out" "$kdtrav" trace @default --rays "$OUT/cg-$r.rays" \
                -o "$OUT/cg-hits.bin" --variant "$v" >/dev/null 2>&1
        done
    done
}

stage_tables() {
    need node "install it with 'apt-get install nodejs'"
    # The lists the ab and cachegrind stages use, so the tables follow them.
    local IFS=';'
    PRIMARY=$PRIMARY AB_SETS="${ab_sets[*]}" AB_PAIRS="${ab_pairs[*]}" CG_VARIANTS="${cg_variants[*]}" \
        node "$repo/bench/tables.js" "$OUT" >"$OUT/tables.md"
    echo "wrote $OUT/tables.md"
}

# Splices the builder rows that `tables` wrote ($OUT/builds.md) into docs/results.md,
# between the builds markers; the rest of the doc is left as it is.
stage_builddocs() {
    need python3 "the splice step (bench/splice_docs.py)"
    [ -f "$OUT/builds.md" ] || { echo "results.sh: $OUT/builds.md missing: run the tables stage first" >&2; exit 1; }
    python3 "$repo/bench/splice_docs.py" "$repo/docs/results.md" "$OUT/builds.md" builds "bench/results.sh buildtime tables builddocs"
    echo "spliced $OUT/builds.md into docs/results.md"
}

stages=("$@")
[ ${#stages[@]} -eq 0 ] && stages=(machine rays info bench sweep buildtime ab tables)
for st in "${stages[@]}"; do
    case $st in
        machine | rays | info | bench | sweep | buildtime | ab | cachegrind | tables | builddocs) "stage_$st" ;;
        *) echo "results.sh: unknown stage '$st' (machine rays info bench sweep buildtime ab cachegrind tables builddocs)" >&2
           exit 2 ;;
    esac
done

#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The packet-tracing measurements of docs/results.md ("Packets"): on the dragon, the
# bunny and the default scene, primary rays (in tile order, so that packets are coherent),
# shadow rays (one per primary hit, to a point light; timed closest-hit and any-hit) and
# random rays, each set in one `kdtrav bench` process that times recursive-direction,
# packet-4/8/16, packet-entry-4/8/16 (entry-point search), on primary and shadow rays
# packet-shaft-4/8/16 (shafts and adaptive tiling), Embree's rtcIntersect1 and
# rtcIntersect4/8/16 (rtcOccluded for any-hit), and on random rays also stream-8 and
# packet-omni-4/8/16 (omnidirectional packets, against kdtrav's best single-ray variants),
# on the same rays in the same order. Then bench/packet_tables.js makes the tables and a
# CSV from the JSON, gnuplot (bench/plot_packets.gp) draws docs/packets.png, and the
# tables replace what lies between the "packets.sh" markers of docs/results.md.
#
# Usage: bench/packets.sh [STAGE...]      stages: bench tables (default: both)
# Environment:
#   BUILD   build directory with kdtrav (default <repo>/build-results)
#   OUT     where JSON, logs and tables go (default $BUILD/packets)
#   MESHES  directory with dragon.ply and bunny.obj or bunny.ply (default /tmp/meshes)
#   REPEAT  timed runs per pass, medians reported (default 5)
#   PRIMARY primary (and shadow) image size (default 1024x1024)
#   RANDOM_RAYS random ray count (default 1048576); DRAGON_RANDOM_RAYS for the dragon
#           (default 524288, as bench/results.sh)
#   SCENES  which of "dragon bunny default" (default all three)
#   SETS    which of "primary shadow random" (default all three); the tables stage reads
#           every JSON in OUT, so a rerun of some sets keeps the others' rows
#   PNG     the figure (default <repo>/docs/packets.png); DOC the results file to update
#           (default <repo>/docs/results.md; DOC= leaves it alone)
# Needs: bash, node (tables), gnuplot with pngcairo (Debian gnuplot-nox).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$repo/build-results}
OUT=${OUT:-$BUILD/packets}
MESHES=${MESHES:-/tmp/meshes}
REPEAT=${REPEAT:-5}
PRIMARY=${PRIMARY:-1024x1024}
RANDOM_RAYS=${RANDOM_RAYS:-1048576}
DRAGON_RANDOM_RAYS=${DRAGON_RANDOM_RAYS:-524288}
PNG=${PNG:-$repo/docs/packets.png}
DOC=${DOC-$repo/docs/results.md}
kdtrav=$BUILD/kdtrav
mkdir -p "$OUT"
read -r -a scenes <<<"${SCENES:-dragon bunny default}"
read -r -a sets <<<"${SETS:-primary shadow random}"

need() {
    command -v "$1" >/dev/null || { echo "packets.sh: $1 not found (needed by this stage): $2" >&2; exit 1; }
}
mesh_of() {
    case $1 in
        dragon) echo "$MESHES/dragon.ply" ;;
        bunny) [ -f "$MESHES/bunny.ply" ] && echo "$MESHES/bunny.ply" || echo "$MESHES/bunny.obj" ;;
        default) echo "@default" ;;
    esac
}
# The options of each ray set.
rays_of() {
    case $1 in
        primary) echo "--rays primary --size $PRIMARY --order tiles" ;;
        shadow) echo "--rays shadow --size $PRIMARY --order tiles --any-hit" ;;
        random) echo "--rays random --count $([ "$2" = dragon ] && echo "$DRAGON_RANDOM_RAYS" || echo "$RANDOM_RAYS")" ;;
    esac
}
# Shafts are for pinhole primary rays and point-light shadow rays.
shaft_of() {
    case $1 in
        random) ;;
        *) echo "--shaft" ;;
    esac
}
# The variants timed besides packet-N and packet-entry-N: the reference, and on random rays
# (the incoherent case omnidirectional packets are for) kdtrav's best single-ray variants
# and packet-omni-N.
variants_of() {
    case $1 in
        random) echo "recursive-direction,stream-8,packet-omni-4,packet-omni-8,packet-omni-16" ;;
        *) echo "recursive-direction" ;;
    esac
}

# Runs a command, logging it with the load average before and after to commands.log.
run() {
    local load0 t0
    load0=$(cut -d' ' -f1-3 /proc/loadavg)
    t0=$(date +%s)
    "$@"
    printf '%s\t%ss\tload %s -> %s\t%s\n' "$(date -u +%FT%TZ)" $(($(date +%s) - t0)) "$load0" \
        "$(cut -d' ' -f1-3 /proc/loadavg)" "$*" >>"$OUT/commands.log"
}

stage_bench() {
    [ -x "$kdtrav" ] || { echo "packets.sh: $kdtrav not found (build with -DKDTRAV_TOOLS=ON)" >&2; exit 1; }
    for s in "${scenes[@]}"; do
        for r in "${sets[@]}"; do
            # shellcheck disable=SC2046 # rays_of's and shaft_of's words are separate options
            run "$kdtrav" bench "$(mesh_of "$s")" $(rays_of "$r" "$s") --variant "$(variants_of "$r")" \
                --packets 4,8,16 --entry $(shaft_of "$r") --peer embree --repeat "$REPEAT" --json >"$OUT/packets-$s-$r.json" \
                2>"$OUT/packets-$s-$r.txt"
        done
    done
}

stage_tables() {
    need node "install it with 'apt-get install nodejs'"
    need gnuplot "install it with 'apt-get install gnuplot-nox'"
    node "$repo/bench/packet_tables.js" "$OUT" "$OUT/packets.csv" >"$OUT/packets.md"
    gnuplot -e "csv='$OUT/packets.csv'; png='$PNG'" "$repo/bench/plot_packets.gp"
    echo "wrote $OUT/packets.md, $OUT/packets.csv and $PNG"
    if [ -n "$DOC" ]; then
        local begin='<!-- packets.sh: begin -->' end='<!-- packets.sh: end -->'
        grep -q "^$begin\$" "$DOC" && grep -q "^$end\$" "$DOC" ||
            { echo "packets.sh: $DOC has no '$begin' ... '$end' lines" >&2; exit 1; }
        awk -v begin="$begin" -v end="$end" -v tables="$OUT/packets.md" '
            $0 == begin { print; while ((getline line < tables) > 0) print line; skip = 1; next }
            $0 == end { skip = 0 }
            !skip' "$DOC" >"$DOC.tmp"
        mv "$DOC.tmp" "$DOC"
        echo "updated $DOC"
    fi
}

stages=("$@")
[ ${#stages[@]} -eq 0 ] && stages=(bench tables)
for st in "${stages[@]}"; do
    case $st in
        bench | tables) "stage_$st" ;;
        *) echo "packets.sh: unknown stage '$st' (bench tables)" >&2; exit 2 ;;
    esac
done

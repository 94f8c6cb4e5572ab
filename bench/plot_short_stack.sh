#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Draws docs/short_stack.png from the CSV of bench/short_stack_sweep (--csv) with gnuplot
# (bench/plot_short_stack.gp). Needs gnuplot with the pngcairo terminal: Debian's
# gnuplot-nox.
# Usage: bench/plot_short_stack.sh SHORT_STACK.csv OUT.png
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ $# -ne 2 ]; then
    echo "usage: $0 SHORT_STACK.csv OUT.png" >&2
    exit 2
fi
csv=$1 png=$2
if ! command -v gnuplot >/dev/null; then
    echo "$0: gnuplot not found; install it with 'apt-get install gnuplot-nox'" >&2
    exit 1
fi
[ -r "$csv" ] || { echo "$0: cannot read $csv" >&2; exit 1; }
# The curves, in CSV order, and for each the index of its scene and of its ray set.
read -r series scene_of rays_of < <(awk -F, '
    NR > 1 && !(($1 "/" $2) in seen) {
        seen[$1 "/" $2] = 1
        if (!($1 in scene)) scene[$1] = ++scenes
        if (!($2 in rays)) rays[$2] = ++ray_sets
        s = s sep $1 "/" $2; c = c sep scene[$1]; r = r sep rays[$2]; sep = " "
    }
    END { gsub(/ /, ",", s); gsub(/ /, ",", c); gsub(/ /, ",", r); print s, c, r }' "$csv")
[ -n "$series" ] || { echo "$0: $csv has no rows" >&2; exit 1; }
gnuplot -e "csv='$csv'; png='$png'; series='${series//,/ }'; scene_of='${scene_of//,/ }'; rays_of='${rays_of//,/ }'" \
    "$here/plot_short_stack.gp"
echo "wrote $png"

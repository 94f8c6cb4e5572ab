# SPDX-License-Identifier: Apache-2.0
# docs/packets.png from the CSV of bench/packet_tables.js: speed (Mrays/s, median CPU
# time, log axis) per packet size (1 = single rays: recursive-direction and
# rtcIntersect1), kdtrav solid, kdtrav with entry-point search (packet-entry-N) dotted and
# Embree dashed, one colour per scene, one panel per ray
# set (primary and random rays closest-hit, shadow rays any-hit).
#
# Run by bench/packets.sh, which sets
#   csv  the CSV (scene,rays,query,who,width,cpu_mrays_per_second), rows of one curve in
#        width order
#   png  the image to write

set datafile separator ","
set terminal pngcairo size 1650,560 font "DejaVu Sans,12" linewidth 1.5
set output png

set logscale x 2
set xrange [0.8:20]
set xtics ("1" 1, "4" 4, "8" 8, "16" 16)
set logscale y
set grid xtics ytics mytics lc rgb "#dddddd"
set key top left box opaque
set xlabel "packet size (rays traced together)"
set ylabel "Mrays/s (median CPU time, log)"

scenes = "dragon bunny default"
colours = "#0072b2 #d55e00 #009e73"  # Okabe and Ito, colour-blind safe
# Column 6 of the rows of one curve; NaN elsewhere, so each curve is one unbroken line.
curve(rays, query, scene, who) = strcol(2) eq rays && strcol(3) eq query && strcol(1) eq scene && \
    strcol(4) eq who ? column(6) : NaN

panel(rays, query, title) = sprintf('set title "%s"; plot ' . \
    'for [i=1:3] csv using 5:(curve("%s", "%s", word(scenes, i), "kdtrav")) with linespoints lw 2 pt 7 ' . \
    'lc rgb word(colours, i) dt 1 title word(scenes, i) . " kdtrav", ' . \
    'for [i=1:3] csv using 5:(curve("%s", "%s", word(scenes, i), "embree")) with linespoints lw 2 pt 5 ' . \
    'lc rgb word(colours, i) dt 2 title word(scenes, i) . " Embree", ' . \
    'for [i=1:3] csv using 5:(curve("%s", "%s", word(scenes, i), "kdtrav-entry")) with linespoints lw 1 pt 6 ' . \
    'lc rgb word(colours, i) dt 3 title word(scenes, i) . " kdtrav entry"', title, rays, query, rays, query, rays, query)

set multiplot layout 1,3 title "Packet tracing: kdtrav packet-N (1 = recursive-direction), packet-entry-N, and Embree rtcIntersectN / rtcOccludedN (1 = rtcIntersect1), 1 thread" font ",14"
eval panel("primary", "closest-hit", "primary rays, 8x8 tiles, closest hit")
eval panel("shadow", "any-hit", "shadow rays, any hit")
eval panel("random", "closest-hit", "random rays, closest hit")
unset multiplot

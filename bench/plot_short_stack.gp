# SPDX-License-Identifier: Apache-2.0
# docs/short_stack.png from the CSV of short_stack_sweep (bench/short_stack_sweep.cpp):
# extra steps over recursive-direction vs the short stack's N, push-down on the left,
# restart from the root on the right, one curve per scene and ray set, on a log axis
# (the excess falls roughly geometrically with N), with Horn et al.'s 3% as a line.
#
# Run by bench/plot_short_stack.sh, which sets
#   csv     the sweep's CSV; the rows of one curve (scene, rays, variant, N = 1..8) are
#           adjacent there, so filtering the other rows out leaves one unbroken line each
#   png     the image to write
#   series  "scene/rays ..." in CSV order; scene_of and rays_of: the 1-based index of
#           each one's scene (its colour) and ray set (solid first, dashed after)

set datafile separator ","
set terminal pngcairo size 1500,620 font "DejaVu Sans,12" linewidth 1.5
set output png

floor = 0.01  # percent: smaller excesses (or none) are drawn on the floor, not lost
set logscale y
set yrange [floor:*]
set format y "%g%%"
set xrange [1:8]
set xtics 1
set grid xtics ytics mytics lc rgb "#dddddd"
set key bottom left box opaque  # the low-N, low-excess corner is empty
set xlabel "N = short-stack entries"
set ylabel sprintf("extra steps vs recursive-direction (log; <= %g%% at the bottom)", floor)

# Colour-blind-safe colours (Okabe and Ito), one per scene.
colours = "#0072b2 #d55e00 #009e73 #cc79a7 #e69f00 #56b4e9"
colour(i) = word(colours, (int(word(scene_of, i)) - 1) % words(colours) + 1)
dash(i) = int(word(rays_of, i)) == 1 ? 1 : 2
# Column 9 (extra_steps_percent) of the rows of one curve; NaN elsewhere.
curve(variant, i) = strcol(4) eq variant && strcol(1) . "/" . strcol(2) eq word(series, i) \
    ? (column(9) > floor ? column(9) : floor) : NaN

horn = 3.0
panel(variant, title) = sprintf('set title "%s"; plot for [i=1:words(series)] csv using 5:(curve("%s", i)) ' . \
    'with linespoints lw 2 pt 7 ps 0.8 lc rgb colour(i) dt dash(i) title word(series, i), ' . \
    'horn with lines lw 1.5 dt 3 lc rgb "#555555" title "Horn et al.: fewer than 3%% more"', title, variant)

set multiplot layout 1,2 title "Short stack: extra steps (inner nodes + leaves, restart walks included) over an unlimited stack" font ",14"
eval panel("short-stack-pushdown", "short stack with push-down")
eval panel("short-stack-restart", "short stack with restart from the root")
unset multiplot

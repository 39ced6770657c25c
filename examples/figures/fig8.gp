# Figure 8: increase in T_m* (dashed) and z_m* (solid) without wall dissipation (e_w = 1), for several N.
if (!exists("src")) src = 'examples/figures'
load src.'/common.gp'
set output dir.'/fig8_no_wall.png'
set title "Figure 8: increase in z_m* (solid) and T_m* (dashed) with no wall dissipation (e_w = 1 against 0.68)\nBrey, R* = 14, e = 0.91, hydrodynamic top J = 0 at z* = 50 (the paper's)" font ',11'
set xlabel 'base velocity V*'
set ylabel 'increase  [%]'
set key top left
set xrange [0.7:1.6]
set yrange [0:*]
f = dir.'/changes.csv'
plot for [k=1:4] f skip 1 using ($1 == NS[k] ? $2 : NaN):7 with linespoints pt 7 ps 0.6 lc rgb NC[k] dt 1 title sprintf('N = %d', NS[k]), \
     for [k=1:4] f skip 1 using ($1 == NS[k] ? $2 : NaN):8 with linespoints pt 6 ps 0.6 lc rgb NC[k] dt 2 notitle

# Figure 5: z_m* (solid) and T_m* (dashed) against V* for several N (hydrodynamic top, with wall dissipation).
if (!exists("src")) src = 'examples/figures'
load src.'/common.gp'
set output dir.'/fig5_zm_Tm.png'
set title 'Figure 5: centre-of-mass height z_m* (solid) and mean temperature T_m* (dashed), Brey, R* = 14' font ',11'
set xlabel 'V*'
set ylabel 'z_m*, T_m*'
set key top left
set xrange [0.7:1.6]
set yrange [0:*]
f = dir.'/grid_hydro.csv'
plot for [k=1:4] f skip 1 using ($1 == NS[k] && strcol(3) eq 'ok' ? $2 : NaN):4 with linespoints pt 7 ps 0.6 lc rgb NC[k] dt 1 title sprintf('N = %d', NS[k]), \
     for [k=1:4] f skip 1 using ($1 == NS[k] && strcol(3) eq 'ok' ? $2 : NaN):5 with linespoints pt 6 ps 0.6 lc rgb NC[k] dt 2 notitle

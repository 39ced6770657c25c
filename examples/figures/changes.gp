# Figures 6 and 7: percentage change of T_m* (col_v/col_r = 4/6) or z_m* (3/5) with the vertical (solid) and
# radial (dashed) criteria against the hydrodynamic top, for several N.
load src.'/common.gp'
set output dir.'/'.outname
set title ttl."\nBrey, R* = 14, e = 0.91, e_w = 0.68; the hydrodynamic top is J = 0 at z* = 50 (the paper's)" font ',11'
set xlabel 'base velocity V*'
set ylabel ylab
set key outside right top
set xrange [0.7:1.6]
set xzeroaxis lt -1 lw 0.5
f = dir.'/changes.csv'
plot for [k=1:4] f skip 1 using ($1 == NS[k] ? $2 : NaN):col_v with linespoints pt 7 ps 0.6 lc rgb NC[k] dt 1 title sprintf('N = %d, {/Symbol h}_v', NS[k]), \
     for [k=1:4] f skip 1 using ($1 == NS[k] ? $2 : NaN):col_r with linespoints pt 6 ps 0.6 lc rgb NC[k] dt 2 title sprintf('N = %d, {/Symbol h}_r', NS[k])

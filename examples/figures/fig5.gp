# Figure 5: z_m* (solid) and T_m* (dashed) against V* for several N (hydrodynamic top at z* = 50, with wall
# dissipation), with the paper's Table 1 (N = 700) on top: its model numbers and the PEPT experiment.
if (!exists("src")) src = 'examples/figures'
load src.'/common.gp'
set output dir.'/fig5_zm_Tm.png'
set title "Figure 5: centre-of-mass height z_m* (solid) and mean temperature T_m* (dashed)\nBrey, R* = 14, e = 0.91, e_w = 0.68, J = 0 at z* = 50; points: the paper's Table 1 (N = 700)" font ',11'
set xlabel 'base velocity V*'
set ylabel 'z_m*, T_m*'
set key top left
set xrange [0.7:1.6]
set yrange [0:*]
f = dir.'/grid_hydro.csv'
t1 = src.'/table1_paper.csv'   # the paper's numbers live in that file, with their source
# lines: this library; black open squares: the paper's model; black filled triangles: PEPT (both for z_m* and T_m*)
plot for [k=1:4] f skip 1 using ($1 == NS[k] && strcol(3) eq 'ok' ? $2 : NaN):4 with linespoints pt 7 ps 0.6 lc rgb NC[k] dt 1 title sprintf('N = %d', NS[k]), \
     for [k=1:4] f skip 1 using ($1 == NS[k] && strcol(3) eq 'ok' ? $2 : NaN):5 with linespoints pt 6 ps 0.6 lc rgb NC[k] dt 2 notitle, \
     NaN with lines lc rgb '#444444' dt 1 title 'z_m* (vibrobed)', \
     NaN with lines lc rgb '#444444' dt 2 title 'T_m* (vibrobed)', \
     t1 using 'V':'zm_model' with points pt 4 ps 1.8 lw 1.2 lc rgb '#000000' title "paper's model, Table 1", \
     t1 using 'V':'Tm_model' with points pt 4 ps 1.8 lw 1.2 lc rgb '#000000' notitle, \
     t1 using 'V':'zm_exp' with points pt 9 ps 1.6 lc rgb '#000000' title 'experiment (PEPT), Table 1', \
     t1 using 'V':'Tm_exp' with points pt 9 ps 1.6 lc rgb '#000000' notitle

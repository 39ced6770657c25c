# z_m* and T_m* against z_top (the height where J = 0 is imposed), each over its open-cell value.
if (!exists("src")) src = 'examples/figures'
load src.'/common.gp'
set terminal pngcairo size 900,420 enhanced font 'DejaVu Sans,10' linewidth 1.5
set output dir.'/ztop.png'
set multiplot layout 1,2 title 'Where the bed is cut off: J = 0 imposed at z_{top}, against the open cell (J -> 0 as z* -> infinity)' font ',11'
f = dir.'/ztop.csv'
set logscale x
set xrange [10:5000]
set xlabel 'z_{top}'
set arrow 1 from 50, graph 0 to 50, graph 1 nohead dt 3 lc rgb '#888888'
set label 1 'the paper: 50' at 53, graph 0.6 textcolor rgb '#666666'
set key bottom right
set ylabel 'z_m*(z_{top}) / z_m*(open cell)'
set yrange [0:1.05]
plot f skip 1 using (strcol(1) eq 'paper_1.142' ? $2 : NaN):($3/$5) w lp pt 7 ps 0.6 lc rgb '#1b9e77' t "paper's bed, V* = 1.142", \
     f skip 1 using (strcol(1) eq 'paper_1.544' ? $2 : NaN):($3/$5) w lp pt 7 ps 0.6 lc rgb '#d95f02' t "paper's bed, V* = 1.544", \
     f skip 1 using (strcol(1) eq 'beads_1mm' ? $2 : NaN):($3/$5) w lp pt 7 ps 0.6 lc rgb '#7570b3' t '1 mm beads, 50 Hz, 1.5 mm', \
     1 w l dt 2 lc rgb '#444444' t 'open cell'
set ylabel 'T_m*(z_{top}) / T_m*(open cell)'
set yrange [0.85:1.6]
set key top right
set label 1 at 53, graph 0.04
plot f skip 1 using (strcol(1) eq 'paper_1.142' ? $2 : NaN):($4/$6) w lp pt 7 ps 0.6 lc rgb '#1b9e77' t "paper's bed, V* = 1.142", \
     f skip 1 using (strcol(1) eq 'paper_1.544' ? $2 : NaN):($4/$6) w lp pt 7 ps 0.6 lc rgb '#d95f02' t "paper's bed, V* = 1.544", \
     f skip 1 using (strcol(1) eq 'beads_1mm' ? $2 : NaN):($4/$6) w lp pt 7 ps 0.6 lc rgb '#7570b3' t '1 mm beads, 50 Hz, 1.5 mm', \
     1 w l dt 2 lc rgb '#444444' t 'open cell'
unset multiplot

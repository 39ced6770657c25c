# The validation picture (validate/report.py runs it): gnuplot -e "prof='..'; summ='..'; blk='..'; outfile='..'"
#   (a) eta(z*) and (b) T*(z*) for the three Table 1 beds: the model (lines) and LAMMPS (points, 1 s.e.),
#       with the PEPT experiment's z_m* and T_m* (Table 1 of the paper) marked;
#   (c) z_m* and T_m* against V*: LAMMPS, the model, PEPT and the paper's own model; the e_w = 0.91 variant;
#   (d) block averaging: the standard error against block length (the plateau).
set terminal pngcairo size 1400,1000 enhanced font 'DejaVu Sans,10' linewidth 1.4
set output outfile
set datafile separator ','
set datafile missing ''
set grid lc rgb '#dddddd'
array C[3] = ['#1b9e77', '#d95f02', '#7570b3']
array VS[3] = ['0.740', '1.142', '1.544']
array PZ[3] = [3.03, 4.94, 7.16]
array PT[3] = [1.73, 3.45, 5.23]
set multiplot layout 2,2 title 'vibrobed (Brey, Warr-Huntley, z_{top} = 50) against LAMMPS soft-sphere DEM: N = 700, d = 5 mm, R = 70 mm, f = 50 Hz, e = e_b = 0.91, e_w = 0.68' font ',11'

# (a) packing fraction
set title '(a) packing fraction: model (lines), LAMMPS (points); PEPT z_m^* (dashed ticks)'
set xlabel 'z* (centre height above the mean base, minus d/2, in d)'
set ylabel '{/Symbol h}'
set xrange [-0.5:25]
set yrange [0:*]
set key top right box opaque
do for [k=1:3] {
  set arrow k from PZ[k], graph 0 to PZ[k], graph 0.12 lc rgb C[k] dt 2 lw 1.5 nohead
  set label k sprintf('PEPT z_m^* = %.2f (V* = %s)', PZ[k], VS[k]) at graph 0.55, graph (0.62 - 0.06*k) left tc rgb C[k] font ',9'
}
set label 4 'dashed ticks on the axis: the PEPT experiment'."'".'s z_m^*' at graph 0.55, graph 0.62 left font ',9'

plot for [k=1:3] prof using ((column(1) == k-1 && strcol(5) eq 'model') ? $6 : NaN):7 with lines lc rgb C[k] lw 2 title 'model V* = '.VS[k], \
     for [k=1:3] prof using ((column(1) == k-1 && strcol(5) eq 'dem') ? $6 : NaN):7:8 with yerrorbars pt 7 ps 0.5 lc rgb C[k] title 'LAMMPS V* = '.VS[k]
unset arrow
unset label

# (b) temperature
set title '(b) granular temperature T* = <(v_z - <v_z>)^2>/(g d): model, LAMMPS; PEPT T_m^* (dashed ticks)'
set ylabel 'T*'
set yrange [0:14]
set key top left box opaque
do for [k=1:3] {
  set arrow k from graph 0.9, first PT[k] to graph 1, first PT[k] lc rgb C[k] dt 2 lw 1.5 nohead
  set label k sprintf('PEPT T_m^* = %.2f (V* = %s)', PT[k], VS[k]) at graph 0.42, graph (0.97 - 0.06*k) left tc rgb C[k] font ',9'
}
set label 4 'dashed ticks at the right: the PEPT experiment'."'".'s T_m^*' at graph 0.42, graph 0.97 left font ',9'

plot for [k=1:3] prof using ((column(1) == k-1 && strcol(5) eq 'model') ? $6 : NaN):9 with lines lc rgb C[k] lw 2 title 'model V* = '.VS[k], \
     for [k=1:3] prof using ((column(1) == k-1 && strcol(5) eq 'dem' && column(11) >= 300) ? $6 : NaN):9:10 with yerrorbars pt 7 ps 0.5 lc rgb C[k] title 'LAMMPS V* = '.VS[k]
unset arrow
unset label

# (c) bulk numbers
set title '(c) z_m^* (blue) and T_m^* (red) against V*'
set xlabel 'V* = A_0 {/Symbol w} / (2^{1/2} (g d)^{1/2})'
set ylabel 'z_m^*, T_m^*'
set xrange [0.65:1.65]
set yrange [0:*]
set key top left box opaque font ',9'
plot summ using ($12 < 0.9 ? $1 : NaN):6 with linespoints lc rgb '#2166ac' pt 6 lw 1.5 title 'z_m^* model (vibrobed)', \
     summ using ($12 < 0.9 ? $1 : NaN):2:3 with yerrorbars lc rgb '#2166ac' pt 7 ps 1.2 title 'z_m^* LAMMPS', \
     summ using 1:8 with points lc rgb '#2166ac' pt 5 ps 1.2 title 'z_m^* PEPT (paper)', \
     summ using 1:10 with points lc rgb '#2166ac' pt 2 ps 1.2 title "z_m^* the paper's model", \
     summ using ($12 < 0.9 ? $1 : NaN):7 with linespoints lc rgb '#b2182b' pt 6 lw 1.5 title 'T_m^* model (vibrobed)', \
     summ using ($12 < 0.9 ? $1 : NaN):4:5 with yerrorbars lc rgb '#b2182b' pt 7 ps 1.2 title 'T_m^* LAMMPS', \
     summ using 1:9 with points lc rgb '#b2182b' pt 5 ps 1.2 title 'T_m^* PEPT (paper)', \
     summ using 1:11 with points lc rgb '#b2182b' pt 2 ps 1.2 title "T_m^* the paper's model", \
     summ using ($12 > 0.9 ? $1 : NaN):2:3 with yerrorbars lc rgb '#2166ac' pt 9 ps 1.4 title 'z_m^* LAMMPS, e_w = 0.91', \
     summ using ($12 > 0.9 ? $1 : NaN):6 with points lc rgb '#2166ac' pt 8 ps 1.4 title 'z_m^* model, e_w = 0.91', \
     summ using ($12 > 0.9 ? $1 : NaN):4:5 with yerrorbars lc rgb '#b2182b' pt 9 ps 1.4 title 'T_m^* LAMMPS, e_w = 0.91', \
     summ using ($12 > 0.9 ? $1 : NaN):7 with points lc rgb '#b2182b' pt 8 ps 1.4 title 'T_m^* model, e_w = 0.91'

# (d) block averaging
set title '(d) block averaging: standard error of the mean against block length (blocks of 2^k frames)'
set xlabel 'block length [s]'
set ylabel 'relative standard error'
set logscale x
set xrange [*:*]
set yrange [0:*]
set format y '%.2g'
set key top left box opaque font ',9'
plot for [k=1:3] blk using ((column(1) == k-1 && strcol(3) eq 'zm' && column(6) >= 8) ? $4 : NaN):9:($8/($7/$9)) with yerrorlines lc rgb C[k] pt 7 ps 0.6 title 'z_m, V* = '.VS[k], \
     for [k=1:3] blk using ((column(1) == k-1 && strcol(3) eq 'Tm' && column(6) >= 8) ? $4 : NaN):9:($8/($7/$9)) with yerrorlines lc rgb C[k] pt 4 ps 0.6 dt 2 title 'T_m, V* = '.VS[k]
unset multiplot

# The validation matrix's picture (validate/matrix.py runs it):
#   gnuplot -e "prof='matrix_profiles.csv'; outfile='matrix_profiles.png'; nb=9; tfile='titles.gp'" validate/matrix.gp
# One panel per bed (up to 3.5 z_m* or the lid): packing fraction eta(z*) (left axis; model line, DEM points) and the temperatures
# (right axis): the model's T* (line), the DEM's vertical T_z* (points, 1 s.e.) and isotropic (T_x+T_y+T_z)/3.
set terminal pngcairo size 1500,1350 enhanced font 'DejaVu Sans,9' linewidth 1.3
set output outfile
load tfile
set datafile separator ','
set grid lc rgb '#e5e5e5'
cols = (nb > 9) ? 4 : 3
rows = int((nb + cols - 1) / cols)
set multiplot layout rows,cols title 'vibrobed (default: Brey flux, paper wall loss, the simulation'."'".'s top) against LAMMPS soft-sphere DEM: the validation matrix' font ',11'
set xlabel 'z* (in d)' offset 0,0.5
set ylabel '{/Symbol h}' offset 1.5,0
set y2label 'T*' offset -1.5,0
set ytics nomirror
set y2tics
set key top right font ',8' samplen 2 spacing 0.9
do for [k=0:nb-1] {
  set title TT[k+1] font ',9' noenhanced
  set xrange [-0.5:XM[k+1]]
  set yrange [0:YM[k+1]]
  set y2range [0:TM[k+1]]
  plot prof using (column(1) == k && strcol(3) eq 'model' ? $4 : NaN):5 with lines lc rgb '#1f78b4' lw 2 title '{/Symbol h} model', \
       prof using (column(1) == k && strcol(3) eq 'dem' ? $4 : NaN):5:6 with yerrorbars pt 7 ps 0.4 lc rgb '#1f78b4' title '{/Symbol h} DEM', \
       prof using (column(1) == k && strcol(3) eq 'model' ? $4 : NaN):7 axes x1y2 with lines lc rgb '#e31a1c' lw 2 title 'T* model', \
       prof using (column(1) == k && strcol(3) eq 'dem' ? $4 : NaN):7:8 axes x1y2 with yerrorbars pt 5 ps 0.35 lc rgb '#e31a1c' title 'T_z* DEM', \
       prof using (column(1) == k && strcol(3) eq 'dem' ? $4 : NaN):9 axes x1y2 with points pt 4 ps 0.45 lc rgb '#ff7f00' title '(T_x+T_y+T_z)/3 DEM'
}
unset multiplot

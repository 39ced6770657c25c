# Figures 2 and 3: T* and eta against z* at V* = 0.74, 1.142, 1.544 for one heat-flux law (flux, lawname):
# the paper's top (J = 0 at z* = 50, solid) and the library's default open cell (J -> 0 as z* -> infinity,
# black dashed), which lie on top of each other below z* = 50; the bottom row shows by how much they differ
# (above z_tail, marked, the open cell is the library's analytic tail, appended by paper_figures.sh).
# Figure 3 adds Brey's law (grey, z_top = 50) for comparison.
load src.'/common.gp'
set terminal pngcairo size 960,860 enhanced font 'DejaVu Sans,10' linewidth 1.5
set output dir.'/'.outname
array VS[3] = ['0.74', '1.142', '1.544']
array LAB[3] = ['(a) V* = 0.74', '(b) V* = 1.14', '(c) V* = 1.54']
p50(i) = dir.'/prof_'.flux.'_'.VS[i].'.csv'
popen(i) = dir.'/prof_'.flux.'_'.VS[i].'_open.csv'
pbrey(i) = dir.'/prof_brey_'.VS[i].'.csv'
pdiff(i) = dir.'/profdiff_'.flux.'_'.VS[i].'.csv'
set multiplot layout 3,3 title sprintf("Figure %s: model profiles with the %s heat flux (N = 700, R* = 14, e = 0.91, e_w = 0.68)\nsolid: J = 0 at z* = 50 (the paper's top); black dashed: open cell (vibrobed's default top)", fignum, lawname) font ',11'
set xrange [0:50]
set key font ',9' box opaque samplen 2.5
do for [i=1:3] {
  set title LAB[i]
  set xlabel ''
  set ylabel (i == 1 ? 'granular temperature T*' : '')
  set yrange [0:*]
  unset key  # one key for both rows, in the eta panel's empty upper right (a T* panel has none to spare)
  if (flux eq 'brey') {
    plot p50(i) using 1:3 with lines lc rgb '#b2182b' lw 2 title 'z_{top} = 50', \
         popen(i) using 1:3 with lines lc rgb '#000000' dt 2 title 'open cell'
  } else {
    plot p50(i) using 1:3 with lines lc rgb '#b2182b' lw 2 title lawname.', z_{top} = 50', \
         popen(i) using 1:3 with lines lc rgb '#000000' dt 2 title lawname.', open cell', \
         pbrey(i) using 1:3 with lines lc rgb '#999999' dt 3 title 'Brey, z_{top} = 50'
  }
}
do for [i=1:3] {
  set title ''
  set ylabel (i == 1 ? 'packing fraction {/Symbol h}' : '')
  set yrange [0:0.2]
  if (i == 1) { set key top right } else { unset key }
  if (flux eq 'brey') {
    plot p50(i) using 1:2 with lines lc rgb '#2166ac' lw 2 title 'z_{top} = 50', \
         popen(i) using 1:2 with lines lc rgb '#000000' dt 2 title 'open cell'
  } else {
    plot p50(i) using 1:2 with lines lc rgb '#2166ac' lw 2 title lawname.', z_{top} = 50', \
         popen(i) using 1:2 with lines lc rgb '#000000' dt 2 title lawname.', open cell', \
         pbrey(i) using 1:2 with lines lc rgb '#999999' dt 3 title 'Brey, z_{top} = 50'
  }
}
# the difference is a fraction of a percent at most, invisible above: its own row, each panel autoscaled
do for [i=1:3] {
  set xlabel 'height z*'
  set ylabel (i == 1 ? "open cell / (z_{top} = 50) - 1  [%]" : '')
  set yrange [*:*]
  set format y '%g'
  if (i == 1) { set key bottom left } else { unset key }
  set xzeroaxis lt -1 lw 0.5
  # above z_tail the open cell is the library's analytic dilute tail, not the integration: mark where
  zt = real(system(sprintf("awk -F, '$1 == \"%s\" && $2 == \"%s\" { print $3 }' %s/prof_ztail.csv", flux, VS[i], dir)))
  unset arrow 1; unset label 1
  if (zt < 50) {
    set arrow 1 from zt, graph 0 to zt, graph 1 nohead dt 3 lc rgb '#666666' lw 0.8
    set label 1 'z_{tail}' at zt, graph 0.1 offset 0.5,0 tc rgb '#555555' font ',9'
  }
  plot pdiff(i) using 1:2 with lines lc rgb '#b2182b' title 'T*', \
       pdiff(i) using 1:3 with lines lc rgb '#2166ac' dt 4 title '{/Symbol h}'
  unset xzeroaxis
}
unset arrow 1; unset label 1
unset multiplot

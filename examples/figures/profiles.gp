# Figures 2 and 3: T* and eta against z* at V* = 0.74, 1.142, 1.544 for one heat-flux law (flux, lawname).
load src.'/common.gp'
set output dir.'/'.outname
array VS[3] = ['0.74', '1.142', '1.544']
array LAB[3] = ['(a) V* = 0.74', '(b) V* = 1.14', '(c) V* = 1.54']
set multiplot layout 2,3 title sprintf('Figure %s: model profiles with the %s heat flux (N = 700, R* = 14, e = 0.91, e_w = 0.68)', fignum, lawname) font ',11'
set xrange [0:30]
set key top right font ',9' nobox
do for [i=1:3] {
  set title LAB[i]
  set xlabel ''
  set ylabel (i == 1 ? 'T*' : '')
  set yrange [0:*]
  if (flux eq 'brey') { unset key; plot dir.'/prof_brey_'.VS[i].'.csv' skip 1 using 1:3 with lines lc rgb '#b2182b' notitle }
  else { if (i == 1) { set key bottom right } else { unset key }
    plot dir.'/prof_'.flux.'_'.VS[i].'.csv' skip 1 using 1:3 with lines lc rgb '#b2182b' title lawname, \
         dir.'/prof_brey_'.VS[i].'.csv' skip 1 using 1:3 with lines lc rgb '#999999' dt 2 title 'Brey' }
}
do for [i=1:3] {
  set title ''
  set xlabel 'z*'
  set ylabel (i == 1 ? 'packing fraction {/Symbol h}' : '')
  set yrange [0:0.2]
  if (flux eq 'brey') { unset key; plot dir.'/prof_brey_'.VS[i].'.csv' skip 1 using 1:2 with lines lc rgb '#2166ac' notitle }
  else { if (i == 1) { set key top right } else { unset key }
    plot dir.'/prof_'.flux.'_'.VS[i].'.csv' skip 1 using 1:2 with lines lc rgb '#2166ac' title lawname, \
         dir.'/prof_brey_'.VS[i].'.csv' skip 1 using 1:2 with lines lc rgb '#999999' dt 2 title 'Brey' }
}
unset multiplot

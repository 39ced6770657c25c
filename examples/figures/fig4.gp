# Figure 4: (a) T* and (b) eta at V* = 1.142 with the vertical and radial Knudsen criteria and the hydrodynamic top.
if (!exists("src")) src = 'examples/figures'
load src.'/common.gp'
set output dir.'/fig4_knudsen.png'
array TOP[3] = ['hydro', 'knudsen-v', 'knudsen-r']
array TTL[3] = ['hydrodynamic top', 'vertical, {/Symbol h}_v', 'radial, {/Symbol h}_r']
array TC[3] = ['#000000', '#b2182b', '#2166ac']
array TDT[3] = [1, 2, 4]
# z_c of the two criteria, for the markers (file: top,zc,zm,Tm)
zcv = real(system(sprintf("awk -F, '$1==\"knudsen-v\"{print $2}' %s/fig4_zc.csv", dir)))
zcr = real(system(sprintf("awk -F, '$1==\"knudsen-r\"{print $2}' %s/fig4_zc.csv", dir)))
set multiplot layout 1,2 title "Figure 4: transition to the Knudsen regime, Brey, N = 700, R* = 14, V* = 1.142\nthe hydrodynamic top is J = 0 at z* = 50 (the paper's); dashed verticals: z_c of each criterion" font ',11'
set xrange [0:50]
set xlabel 'height z*'
set arrow 1 from zcv, graph 0 to zcv, graph 1 nohead dt 2 lc rgb '#b2182b' lw 0.8
set arrow 2 from zcr, graph 0 to zcr, graph 1 nohead dt 4 lc rgb '#2166ac' lw 0.8
set label 1 sprintf('z_c = %.1f', zcv) at zcv, graph 0.93 offset 0.8,0 tc rgb '#b2182b' font ',9'
set label 2 sprintf('z_c = %.1f', zcr) at zcr, graph 0.86 offset 0.8,0 tc rgb '#2166ac' font ',9'
set title '(a) temperature'
set ylabel 'granular temperature T*'
set yrange [0:*]
# the key fills (a)'s empty lower right (T* < 3 above z* = 15), clear of every curve
set key at graph 0.98, graph 0.05 right bottom font ',9' box opaque width -3 samplen 2.5
plot for [i=1:3] dir.'/fig4_'.TOP[i].'.csv' skip 1 using 1:3 with lines lc rgb TC[i] dt TDT[i] title TTL[i]
set title '(b) packing fraction (log scale)'
set ylabel 'packing fraction {/Symbol h}'
set logscale y
set format y '10^{%T}'
set yrange [1e-6:0.3]
unset key
plot for [i=1:3] dir.'/fig4_'.TOP[i].'.csv' skip 1 using 1:2 with lines lc rgb TC[i] dt TDT[i] title TTL[i]
unset multiplot

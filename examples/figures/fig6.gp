if (!exists("src")) src = 'examples/figures'
outname = 'fig6_knudsen_Tm.png'; col_v = 4; col_r = 6
ttl = 'Figure 6: change in T_m* with the vertical (solid) and radial (dashed) Knudsen criteria'
ylab = 'change in T_m* against the hydrodynamic top  [%]'
load src.'/changes.gp'

if (!exists("src")) src = 'examples/figures'
outname = 'fig7_knudsen_zm.png'; col_v = 3; col_r = 5
ttl = 'Figure 7: change in z_m* with the vertical (solid) and radial (dashed) Knudsen criteria'
ylab = 'change in z_m* against the hydrodynamic top  [%]'
load src.'/changes.gp'

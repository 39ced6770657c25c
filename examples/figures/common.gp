# Shared look of the paper's figures (loaded by fig*.gp; dir = the data directory, set by paper_figures.sh).
if (!exists("dir")) dir = 'build/figures'
set terminal pngcairo size 800,500 enhanced font 'DejaVu Sans,10' linewidth 1.5
set datafile separator ','
set datafile missing ''
set grid lc rgb '#dddddd'
set key box opaque samplen 2.5 spacing 1.1 width 1
# one colour per N of the grids (350, 500, 700, 1000)
array NS[4] = [350, 500, 700, 1000]
array NC[4] = ['#1b9e77', '#d95f02', '#7570b3', '#e7298a']

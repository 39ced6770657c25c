# One bed's profile from `vibrobed profile` (CSV: '# ' comment lines, a z,eta,T header, rows): T* and eta
# against z*. The bed and its bulk results, read from the comment lines, become the title.
#
#   ./build/vibrobed profile --V 1.5 > my.csv && gnuplot -e "in='my.csv'; out='my.png'" examples/figures/profile.gp
#
# Optional: logeta=1 draws eta on a log scale (the dilute top is invisible on a linear one); zmax=Z cuts the
# z* axis at Z. An open cell's rows stop at z_tail (where the library's analytic tail takes over), a Knudsen
# top's at z_c: the plot shows what the CSV holds. `make plot-profile ARGS="--V 1.5"` runs the whole route.
if (!exists("in")) { print "profile.gp: give the CSV: gnuplot -e \"in='my.csv'; out='my.png'\" profile.gp"; exit status 2 }
if (!exists("out")) out = in.'.png'
if (!exists("logeta")) logeta = 0
# the comment lines (absent with --no-header): the bed, the model, the result, trimmed to what a title needs
meta(key) = system(sprintf("sed -n 's/^# %s: //p' '%s' | head -1", key, in))
bed = meta('bed'); model = meta('model')
num(key) = system(sprintf("sed -n 's/^# result: .*%s \\([^ ,]*\\).*/\\1/p' '%s' | head -1", key, in))
zm = num('z_m\*'); Tm = num('T_m\*')
res = (zm ne '' && Tm ne '') ? sprintf('z_m* = %.4g, T_m* = %.4g', real(zm), real(Tm)) : ''
set terminal pngcairo size 900,420 enhanced font 'DejaVu Sans,10' linewidth 1.5
set output out
set datafile separator ','
set grid lc rgb '#dddddd'
# '*' is an enhanced-text operator only after '_' or '^'; the CLI's text is shown as printed
ttl = (bed ne '' ? bed."\n".model.(res ne '' ? ";  ".res : '') : in)
set multiplot layout 1,2 title ttl noenhanced font ',10'
if (exists("zmax")) { set xrange [0:zmax] } else { set xrange [0:*] }
set xlabel 'height z*'
unset key
set title 'granular temperature'
set ylabel 'T*'
set yrange [0:*]
plot in using 'z':'T' with lines lc rgb '#b2182b'
set title 'packing fraction'
set ylabel '{/Symbol h}'
if (logeta) { set logscale y; set format y '10^{%T}'; set yrange [*:*] } else { set yrange [0:*] }
plot in using 'z':'eta' with lines lc rgb '#2166ac'
unset multiplot

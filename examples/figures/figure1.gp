# Figure 1 of the paper, redrawn: I_e* against T* for V* = 0.2 ... 1.6, e_b = 0.91.
# (a) Warr-Huntley (triangle), (b) Richman, (c) the exact sinusoidal base , (d) sine vs triangle.
# Usage: figure1 > figure1.csv && gnuplot figure1.gp   (writes figure1.png)
set datafile separator ","
set terminal pngcairo size 1500,1100 font ",11"
set output "figure1.png"
set multiplot layout 2,2 title "Energy input integral I_e^* = I_e/(g^2 d^2), base-particle restitution e_b = 0.91"
set logscale x
set xrange [0.01:20]
set yrange [-20:120]
set xlabel "T^*"
set ylabel "I_e^*"
set grid
set key top left reverse Left font ",9"
set style line 100 lc rgb "black" lw 1
Vs = "0.20 0.40 0.60 0.80 1.00 1.20 1.40 1.60"
col(i) = hsv2rgb((i - 1) / 9.0, 0.9, 0.8)
set xzeroaxis ls 100
set title "(a) Warr and Huntley: triangular base, velocity +-V^*"
plot for [i=1:8] "figure1.csv" using 1:(abs($2 - word(Vs, i) + 0) < 1e-9 ? $3 : 1/0) with lines lw 2 lc rgb col(i) title "V^* = ".word(Vs, i)
set title "(b) Richman: Gaussian boundary velocity, variance V^{*2}"
plot for [i=1:8] "figure1.csv" using 1:(abs($2 - word(Vs, i) + 0) < 1e-9 ? $4 : 1/0) with lines lw 2 lc rgb col(i) title "V^* = ".word(Vs, i)
set title "(c) sinusoidal base A_0 sin(wt), rms velocity V^* = A_0 w/sqrt(2 g d) (exact)"
plot for [i=1:8] "figure1.csv" using 1:(abs($2 - word(Vs, i) + 0) < 1e-9 ? $5 : 1/0) with lines lw 2 lc rgb col(i) title "V^* = ".word(Vs, i)
set title "(d) sine / triangle at equal rms velocity: I_e^*(sine)/I_e^*(WH) against T^*/V^{*2}"
set xlabel "T^*/V^{*2}"
set ylabel "ratio"
set xrange [0.01:15]
set yrange [0:1.2]
set key bottom right
plot "figure1.csv" using ($1/($2*$2)):(abs($2 - 1.0) < 1e-9 ? $5/$3 : 1/0) with lines lw 2 lc rgb "black" title "V^* = 1 (any V^*: it is a function of T^*/V^{*2})"
unset multiplot

# densus-analyze figure; data in collapse_optimum.dat
set encoding utf8
set multiplot layout 2,2 title 'Scaling relations (spheres, optimised weights, constrained; bars: 1 s.e.)' @FT noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 2
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 7.2
set title '(a) μ/J = F_{1a}(φ)' @FL
set xlabel 'φ' @FL
set ylabel 'μ/J' @FL
set tics @FS
set yrange [1.631176574:48656.36427]
set xrange [0.45:0.7]
set xtics 0.05
set logscale y
set format y '10^{%T}'
set arrow from 0.6289193532, graph 0 to 0.6289193532, graph 1 nohead dt 2 lc rgb '#888888'
plot 'collapse_optimum.dat' index 0 using 1:2:3 with yerrorbars pt 6 ps 0.7 lc rgb '#1f77b4' title 'IH φ̄ 0.500' noenhanced, \
     'collapse_optimum.dat' index 1 using 1:2:3 with yerrorbars pt 4 ps 0.7 lc rgb '#d62728' title 'IH φ̄ 0.550' noenhanced, \
     'collapse_optimum.dat' index 2 using 1:2:3 with yerrorbars pt 8 ps 0.7 lc rgb '#2ca02c' title 'IH φ̄ 0.590' noenhanced, \
     'collapse_optimum.dat' index 3 using 1:2:3 with yerrorbars pt 10 ps 0.7 lc rgb '#9467bd' title 'IH φ̄ 0.600' noenhanced, \
     'collapse_optimum.dat' index 4 using 1:2:3 with yerrorbars pt 7 ps 1.44 lc rgb '#000000' title 'homogeneous' noenhanced, \
     'collapse_optimum.dat' index 5 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'F1a_H' noenhanced, \
     'collapse_optimum.dat' index 6 using 1:2 with lines lw 2 dt 2 lc rgb '#000000' title 'F1a_IH' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 2
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 7.2
set title '(b) J/Θ_s^{0.937} = F_{1b}(φ)' @FL
set xlabel 'φ' @FL
set ylabel 'J/Θ_s^{0.937}' @FL
set tics @FS
set yrange [0.0004920599406:4.448742452]
set xrange [0.45:0.7]
set xtics 0.05
set logscale y
set format y '10^{%T}'
plot 'collapse_optimum.dat' index 7 using 1:2:3 with yerrorbars pt 6 ps 0.7 lc rgb '#1f77b4' title 'IH φ̄ 0.500' noenhanced, \
     'collapse_optimum.dat' index 8 using 1:2:3 with yerrorbars pt 4 ps 0.7 lc rgb '#d62728' title 'IH φ̄ 0.550' noenhanced, \
     'collapse_optimum.dat' index 9 using 1:2:3 with yerrorbars pt 8 ps 0.7 lc rgb '#2ca02c' title 'IH φ̄ 0.590' noenhanced, \
     'collapse_optimum.dat' index 10 using 1:2:3 with yerrorbars pt 10 ps 0.7 lc rgb '#9467bd' title 'IH φ̄ 0.600' noenhanced, \
     'collapse_optimum.dat' index 11 using 1:2:3 with yerrorbars pt 7 ps 1.44 lc rgb '#000000' title 'homogeneous' noenhanced, \
     'collapse_optimum.dat' index 12 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'F1b' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 2
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 6.4
set title '(c) μ^{1.37} Θ_s^{0.626} = F_2(J)' @FL
set xlabel 'J' @FL
set ylabel 'μ^{1.37} Θ_s^{0.626}' @FL
set tics @FS
set yrange [6.708954116e-05:4.765759377]
set logscale x
set format x '10^{%T}'
set logscale y
set format y '10^{%T}'
set arrow from 0.01, graph 0 to 0.01, graph 1 nohead dt 2 lc rgb '#888888'
set arrow from 0.0005, graph 0 to 0.0005, graph 1 nohead dt 2 lc rgb '#888888'
plot 'collapse_optimum.dat' index 13 using 1:2:3 with yerrorbars pt 6 ps 0.7 lc rgb '#1f77b4' title 'IH φ̄ 0.500' noenhanced, \
     'collapse_optimum.dat' index 14 using 1:2:3 with yerrorbars pt 4 ps 0.7 lc rgb '#d62728' title 'IH φ̄ 0.550' noenhanced, \
     'collapse_optimum.dat' index 15 using 1:2:3 with yerrorbars pt 8 ps 0.7 lc rgb '#2ca02c' title 'IH φ̄ 0.590' noenhanced, \
     'collapse_optimum.dat' index 16 using 1:2:3 with yerrorbars pt 10 ps 0.7 lc rgb '#9467bd' title 'IH φ̄ 0.600' noenhanced, \
     'collapse_optimum.dat' index 17 using 1:2:3 with yerrorbars pt 7 ps 1.44 lc rgb '#000000' title 'homogeneous' noenhanced, \
     'collapse_optimum.dat' index 18 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'F2' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 2
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 6.4
set title '(d) J/(μ^{0.351} Θ_s) = F_3(φ)' @FL
set xlabel 'φ' @FL
set ylabel 'J/(μ^{0.351} Θ_s)' @FL
set tics @FS
set yrange [0.001833327843:4.216592676]
set xrange [0.45:0.7]
set xtics 0.05
set logscale y
set format y '10^{%T}'
plot 'collapse_optimum.dat' index 19 using 1:2:3 with yerrorbars pt 6 ps 0.7 lc rgb '#1f77b4' title 'IH φ̄ 0.500' noenhanced, \
     'collapse_optimum.dat' index 20 using 1:2:3 with yerrorbars pt 4 ps 0.7 lc rgb '#d62728' title 'IH φ̄ 0.550' noenhanced, \
     'collapse_optimum.dat' index 21 using 1:2:3 with yerrorbars pt 8 ps 0.7 lc rgb '#2ca02c' title 'IH φ̄ 0.590' noenhanced, \
     'collapse_optimum.dat' index 22 using 1:2:3 with yerrorbars pt 10 ps 0.7 lc rgb '#9467bd' title 'IH φ̄ 0.600' noenhanced, \
     'collapse_optimum.dat' index 23 using 1:2:3 with yerrorbars pt 7 ps 1.44 lc rgb '#000000' title 'homogeneous' noenhanced, \
     'collapse_optimum.dat' index 24 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'F3' noenhanced
unset multiplot

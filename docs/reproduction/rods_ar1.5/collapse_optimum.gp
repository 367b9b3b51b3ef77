# densus-analyze figure; data in collapse_optimum.dat
set encoding utf8
set multiplot layout 1,3 title 'Scaling relations (rods, optimised weights)' @FT noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set title '(a) J/Θ_s^{1.08} = F_{1b}(φ)' @FL
set xlabel 'φ' @FL
set ylabel 'J/Θ_s^{1.08}' @FL
set tics @FS
set yrange [0.01932337773:9.284655726]
set logscale y
set format y '10^{%T}'
plot 'collapse_optimum.dat' index 0 using 1:2 with points pt 7 ps 0.9 lc rgb '#000000' title 'homogeneous' noenhanced, \
     'collapse_optimum.dat' index 1 using 1:2 with points pt 6 ps 0.7 lc rgb '#1f77b4' title 'inhomogeneous (one colour per run)' noenhanced, \
     'collapse_optimum.dat' index 2 using 1:2 with points pt 4 ps 0.7 lc rgb '#d62728' title '' noenhanced, \
     'collapse_optimum.dat' index 3 using 1:2 with points pt 8 ps 0.7 lc rgb '#2ca02c' title '' noenhanced, \
     'collapse_optimum.dat' index 4 using 1:2 with points pt 10 ps 0.7 lc rgb '#9467bd' title '' noenhanced, \
     'collapse_optimum.dat' index 5 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'F1b' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set title '(b) μ^{1.31} Θ_s^{0.693} = F_2(J)' @FL
set xlabel 'J' @FL
set ylabel 'μ^{1.31} Θ_s^{0.693}' @FL
set tics @FS
set yrange [0.000540278186:1.916793627]
set logscale x
set format x '10^{%T}'
set logscale y
set format y '10^{%T}'
set arrow from 0.02, graph 0 to 0.02, graph 1 nohead dt 2 lc rgb '#888888'
set arrow from 0.0008, graph 0 to 0.0008, graph 1 nohead dt 2 lc rgb '#888888'
plot 'collapse_optimum.dat' index 6 using 1:2 with points pt 7 ps 0.9 lc rgb '#000000' title 'homogeneous' noenhanced, \
     'collapse_optimum.dat' index 7 using 1:2 with points pt 6 ps 0.7 lc rgb '#1f77b4' title 'inhomogeneous (one colour per run)' noenhanced, \
     'collapse_optimum.dat' index 8 using 1:2 with points pt 4 ps 0.7 lc rgb '#d62728' title '' noenhanced, \
     'collapse_optimum.dat' index 9 using 1:2 with points pt 8 ps 0.7 lc rgb '#2ca02c' title '' noenhanced, \
     'collapse_optimum.dat' index 10 using 1:2 with points pt 10 ps 0.7 lc rgb '#9467bd' title '' noenhanced, \
     'collapse_optimum.dat' index 11 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'F2' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set title '(c) J/(μ^{0.447} Θ_s) = F_3(φ)' @FL
set xlabel 'φ' @FL
set ylabel 'J/(μ^{0.447} Θ_s)' @FL
set tics @FS
set yrange [0.0282528176:7.712710036]
set logscale y
set format y '10^{%T}'
plot 'collapse_optimum.dat' index 12 using 1:2 with points pt 7 ps 0.9 lc rgb '#000000' title 'homogeneous' noenhanced, \
     'collapse_optimum.dat' index 13 using 1:2 with points pt 6 ps 0.7 lc rgb '#1f77b4' title 'inhomogeneous (one colour per run)' noenhanced, \
     'collapse_optimum.dat' index 14 using 1:2 with points pt 4 ps 0.7 lc rgb '#d62728' title '' noenhanced, \
     'collapse_optimum.dat' index 15 using 1:2 with points pt 8 ps 0.7 lc rgb '#2ca02c' title '' noenhanced, \
     'collapse_optimum.dat' index 16 using 1:2 with points pt 10 ps 0.7 lc rgb '#9467bd' title '' noenhanced, \
     'collapse_optimum.dat' index 17 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'F3' noenhanced
unset multiplot

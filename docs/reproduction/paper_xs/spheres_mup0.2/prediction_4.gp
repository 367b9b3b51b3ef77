# densus-analyze figure; data in prediction_4.dat
set encoding utf8
set multiplot layout 2,2 title "Prediction from the imposed flow (sinusoidal, φ̄ = 0.6)\nP = 0.592 (68 % band 0.469–0.755), measured 0.796 (error -26 %)" @FT noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 3
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 4.8
set title '(a) φ (RMS error 0.0126)' @FL
set xlabel 'y / a' @FL
set ylabel 'φ' @FL
set tics @FS
plot 'prediction_4.dat' index 0 using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'simulation' noenhanced, \
     'prediction_4.dat' index 1 using 1:2 with lines lw 2.5 lc rgb '#2ca02c' title 'prediction' noenhanced, \
     'prediction_4.dat' index 2 using 1:2 with lines lw 1.2 dt 2 lc rgb '#2ca02c' title '68 % band' noenhanced, \
     'prediction_4.dat' index 3 using 1:2 with lines lw 1.2 dt 2 lc rgb '#2ca02c' title '' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 3
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 4.8
set title '(b) J (RMS rel. error 1)' @FL
set xlabel 'y / a' @FL
set ylabel 'J' @FL
set tics @FS
set logscale y
set format y '10^{%T}'
plot 'prediction_4.dat' index 4 using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'simulation' noenhanced, \
     'prediction_4.dat' index 5 using 1:2 with lines lw 2.5 lc rgb '#2ca02c' title 'prediction' noenhanced, \
     'prediction_4.dat' index 6 using 1:2 with lines lw 1.2 dt 2 lc rgb '#2ca02c' title '68 % band' noenhanced, \
     'prediction_4.dat' index 7 using 1:2 with lines lw 1.2 dt 2 lc rgb '#2ca02c' title '' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 3
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 4.8
set title '(c) μ (RMS rel. error 0.13)' @FL
set xlabel 'y / a' @FL
set ylabel '|μ|' @FL
set tics @FS
plot 'prediction_4.dat' index 8 using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'simulation' noenhanced, \
     'prediction_4.dat' index 9 using 1:2 with lines lw 2.5 lc rgb '#2ca02c' title 'prediction' noenhanced, \
     'prediction_4.dat' index 10 using 1:2 with lines lw 1.2 dt 2 lc rgb '#2ca02c' title '68 % band' noenhanced, \
     'prediction_4.dat' index 11 using 1:2 with lines lw 1.2 dt 2 lc rgb '#2ca02c' title '' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 3
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 4.8
set title '(d) Θ_s (RMS rel. error 1.7)' @FL
set xlabel 'y / a' @FL
set ylabel 'Θ_s' @FL
set tics @FS
set logscale y
set format y '10^{%T}'
plot 'prediction_4.dat' index 12 using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'simulation' noenhanced, \
     'prediction_4.dat' index 13 using 1:2 with lines lw 2.5 lc rgb '#2ca02c' title 'prediction' noenhanced, \
     'prediction_4.dat' index 14 using 1:2 with lines lw 1.2 dt 2 lc rgb '#2ca02c' title '68 % band' noenhanced, \
     'prediction_4.dat' index 15 using 1:2 with lines lw 1.2 dt 2 lc rgb '#2ca02c' title '' noenhanced
unset multiplot

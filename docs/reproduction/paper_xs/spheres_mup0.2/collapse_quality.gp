# densus-analyze figure; data in collapse_quality.dat
set encoding utf8
set multiplot layout 1,3 title 'Collapse quality S (Houdayer–Hartmann) against the free weight (the predictions use the constrained weights)' @FT noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 2
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 5.6
set title 'F1b: s = 0.937 (constrained; free 1.01)' @FL
set xlabel 's' @FL
set ylabel 'S' @FL
set tics @FS
set logscale y
set format y '10^{%T}'
set arrow from 0.8689320304, graph 0 to 0.8689320304, graph 1 nohead dt 2 lc rgb '#888888'
set arrow from 1.152258121, graph 0 to 1.152258121, graph 1 nohead dt 2 lc rgb '#888888'
plot 'collapse_quality.dat' index 0 using 1:2 with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '#1f77b4' title 'S' noenhanced, \
     'collapse_quality.dat' index 1 using 1:2 with points pt 7 ps 1.98 lc rgb '#000000' title 'free optimum' noenhanced, \
     'collapse_quality.dat' index 2 using 1:2 with points pt 8 ps 1.54 lc rgb '#2ca02c' title 'constrained (used)' noenhanced, \
     'collapse_quality.dat' index 3 using 1:2 with points pt 7 ps 1.32 lc rgb '#d62728' title 'paper (1)' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 3
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 5.6
set title 'F2: p = 1.37 (optimum)' @FL
set xlabel 'p' @FL
set ylabel 'S' @FL
set tics @FS
set logscale y
set format y '10^{%T}'
set arrow from 1.209511001, graph 0 to 1.209511001, graph 1 nohead dt 2 lc rgb '#888888'
set arrow from 1.572926388, graph 0 to 1.572926388, graph 1 nohead dt 2 lc rgb '#888888'
plot 'collapse_quality.dat' index 4 using 1:2 with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '#1f77b4' title 'S' noenhanced, \
     'collapse_quality.dat' index 5 using 1:2 with points pt 7 ps 1.98 lc rgb '#000000' title 'optimum' noenhanced, \
     'collapse_quality.dat' index 6 using 1:2 with points pt 7 ps 1.32 lc rgb '#d62728' title 'paper (1.4)' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 2
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 5.6
set title 'F3: r = 0.351 (constrained; free 0.287)' @FL
set xlabel 'r' @FL
set ylabel 'S' @FL
set tics @FS
set logscale y
set format y '10^{%T}'
set arrow from -0.0591001658, graph 0 to -0.0591001658, graph 1 nohead dt 2 lc rgb '#888888'
set arrow from 0.6912293484, graph 0 to 0.6912293484, graph 1 nohead dt 2 lc rgb '#888888'
plot 'collapse_quality.dat' index 7 using 1:2 with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '#1f77b4' title 'S' noenhanced, \
     'collapse_quality.dat' index 8 using 1:2 with points pt 7 ps 1.98 lc rgb '#000000' title 'free optimum' noenhanced, \
     'collapse_quality.dat' index 9 using 1:2 with points pt 8 ps 1.54 lc rgb '#2ca02c' title 'constrained (used)' noenhanced, \
     'collapse_quality.dat' index 10 using 1:2 with points pt 7 ps 1.32 lc rgb '#d62728' title 'paper (1.1)' noenhanced
unset multiplot

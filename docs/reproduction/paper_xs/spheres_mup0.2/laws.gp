# densus-analyze figure; data in laws.dat
set encoding utf8
set multiplot layout 2,2 title 'Homogeneous laws (lines: fits to the homogeneous points; bars: 1 s.e.)' @FT noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 1
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 8.8
set title '(a) μ(J)' @FL
set xlabel 'J' @FL
set ylabel 'μ' @FL
set tics @FS
set yrange [-0.1661277889:2.717384573]
set logscale x
set format x '10^{%T}'
plot 'laws.dat' index 0 using 1:2:3 with yerrorbars pt 6 ps 0.7 lc rgb '#1f77b4' title 'IH φ̄ 0.500' noenhanced, \
     'laws.dat' index 1 using 1:2:3 with yerrorbars pt 4 ps 0.7 lc rgb '#d62728' title 'IH φ̄ 0.550' noenhanced, \
     'laws.dat' index 2 using 1:2:3 with yerrorbars pt 8 ps 0.7 lc rgb '#2ca02c' title 'IH φ̄ 0.590' noenhanced, \
     'laws.dat' index 3 using 1:2:3 with yerrorbars pt 10 ps 0.7 lc rgb '#9467bd' title 'IH φ̄ 0.600' noenhanced, \
     'laws.dat' index 4 using 1:2:3 with yerrorbars pt 7 ps 1.44 lc rgb '#000000' title 'homogeneous' noenhanced, \
     'laws.dat' index 5 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'fit: mu = mu_J + A J^alpha' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 1
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 8.8
set title '(b) φ(J)' @FL
set xlabel 'J' @FL
set ylabel 'φ' @FL
set tics @FS
set yrange [0.4337743613:0.675784968]
set logscale x
set format x '10^{%T}'
plot 'laws.dat' index 6 using 1:2:3 with yerrorbars pt 6 ps 0.7 lc rgb '#1f77b4' title 'IH φ̄ 0.500' noenhanced, \
     'laws.dat' index 7 using 1:2:3 with yerrorbars pt 4 ps 0.7 lc rgb '#d62728' title 'IH φ̄ 0.550' noenhanced, \
     'laws.dat' index 8 using 1:2:3 with yerrorbars pt 8 ps 0.7 lc rgb '#2ca02c' title 'IH φ̄ 0.590' noenhanced, \
     'laws.dat' index 9 using 1:2:3 with yerrorbars pt 10 ps 0.7 lc rgb '#9467bd' title 'IH φ̄ 0.600' noenhanced, \
     'laws.dat' index 10 using 1:2:3 with yerrorbars pt 7 ps 1.44 lc rgb '#000000' title 'homogeneous' noenhanced, \
     'laws.dat' index 11 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'fit: phi = phi_J^H - B J^beta' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 1
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 8.8
set title '(c) Θ_s(J)' @FL
set xlabel 'J' @FL
set ylabel 'Θ_s' @FL
set tics @FS
set yrange [0.0006570589832:0.8831197733]
set logscale x
set format x '10^{%T}'
set logscale y
set format y '10^{%T}'
plot 'laws.dat' index 12 using 1:2:3 with yerrorbars pt 6 ps 0.7 lc rgb '#1f77b4' title 'IH φ̄ 0.500' noenhanced, \
     'laws.dat' index 13 using 1:2:3 with yerrorbars pt 4 ps 0.7 lc rgb '#d62728' title 'IH φ̄ 0.550' noenhanced, \
     'laws.dat' index 14 using 1:2:3 with yerrorbars pt 8 ps 0.7 lc rgb '#2ca02c' title 'IH φ̄ 0.590' noenhanced, \
     'laws.dat' index 15 using 1:2:3 with yerrorbars pt 10 ps 0.7 lc rgb '#9467bd' title 'IH φ̄ 0.600' noenhanced, \
     'laws.dat' index 16 using 1:2:3 with yerrorbars pt 7 ps 1.44 lc rgb '#000000' title 'homogeneous' noenhanced, \
     'laws.dat' index 17 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'fit: Theta_s = G J^gamma' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 1
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 8.8
set title '(d) φ(Θ_s)' @FL
set xlabel 'Θ_s' @FL
set ylabel 'φ' @FL
set tics @FS
set yrange [0.4337743613:0.675784968]
set logscale x
set format x '10^{%T}'
plot 'laws.dat' index 18 using 1:2:3 with yerrorbars pt 6 ps 0.7 lc rgb '#1f77b4' title 'IH φ̄ 0.500' noenhanced, \
     'laws.dat' index 19 using 1:2:3 with yerrorbars pt 4 ps 0.7 lc rgb '#d62728' title 'IH φ̄ 0.550' noenhanced, \
     'laws.dat' index 20 using 1:2:3 with yerrorbars pt 8 ps 0.7 lc rgb '#2ca02c' title 'IH φ̄ 0.590' noenhanced, \
     'laws.dat' index 21 using 1:2:3 with yerrorbars pt 10 ps 0.7 lc rgb '#9467bd' title 'IH φ̄ 0.600' noenhanced, \
     'laws.dat' index 22 using 1:2:3 with yerrorbars pt 7 ps 1.44 lc rgb '#000000' title 'homogeneous' noenhanced, \
     'laws.dat' index 23 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'fit: phi = phi_J^H - D Theta_s^delta' noenhanced
unset multiplot

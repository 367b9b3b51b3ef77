# densus-analyze figure; data in profiles_1.dat
set encoding utf8
set multiplot layout 3,3 title "Profiles of mean of 2 runs (IH_phi0.500_s1.h5, IH_phi0.500_s2.h5)\nsinusoidal, strain 12–24, 2425 snapshots; simulation units a = η = ρ = 1" @FT noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 2
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 5.6
set title 'particle velocity' @FL
set xlabel 'y / a' @FL
set ylabel 'u_x' @FL
set tics @FS
set xrange [0:40]
plot 'profiles_1.dat' index 0 using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'particles' noenhanced, \
     'profiles_1.dat' index 1 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'imposed U∞(y)' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 1
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 5.6
set title 'shear rate' @FL
set xlabel 'y / a' @FL
set ylabel 'du_x/dy' @FL
set tics @FS
set xrange [0:40]
plot 'profiles_1.dat' index 2 using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title 'particles' noenhanced, \
     'profiles_1.dat' index 3 using 1:2 with lines lw 2 dt 1 lc rgb '#000000' title 'imposed γ̇∞ = dU∞/dy' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 1
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 5.6
set title 'velocity fluctuation' @FL
set xlabel 'y / a' @FL
set ylabel 'δu' @FL
set tics @FS
set xrange [0:40]
plot 'profiles_1.dat' index 4 using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title '' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 3
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 5.6
set title 'pressure and normal stresses' @FL
set xlabel 'y / a' @FL
set ylabel 'P, -σ_{αα}' @FL
set tics @FS
set xrange [0:40]
plot 'profiles_1.dat' index 5 using 1:2 with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '#1f77b4' title 'P (local)' noenhanced, \
     'profiles_1.dat' index 6 using 1:2 with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '#d62728' title '-σxx' noenhanced, \
     'profiles_1.dat' index 7 using 1:2 with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '#2ca02c' title '-σyy' noenhanced, \
     'profiles_1.dat' index 8 using 1:2 with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '#9467bd' title '-σzz' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 1
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 5.6
set title 'shear stress' @FL
set xlabel 'y / a' @FL
set ylabel 'σ_{xy}' @FL
set tics @FS
set xrange [0:40]
plot 'profiles_1.dat' index 9 using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title '' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 2
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set bmargin 5.6
set title 'volume fraction' @FL
set xlabel 'y / a' @FL
set ylabel 'φ' @FL
set tics @FS
set xrange [0:40]
plot 'profiles_1.dat' index 10 using 1:2 with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '#1f77b4' title 'by centre' noenhanced, \
     'profiles_1.dat' index 11 using 1:2 with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '#d62728' title 'slab overlap' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 1
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set title 'viscous number' @FL
set xlabel 'y / a' @FL
set ylabel 'J' @FL
set tics @FS
set xrange [0:40]
set logscale y
set format y '10^{%T}'
plot 'profiles_1.dat' index 12 using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title '' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 1
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set title 'friction coefficient' @FL
set xlabel 'y / a' @FL
set ylabel '|μ|' @FL
set tics @FS
set xrange [0:40]
plot 'profiles_1.dat' index 13 using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title '' noenhanced
reset
set border lw 1.2
set tics nomirror out scale 0.6
set mxtics
set mytics
set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols 1
set grid xtics ytics lc rgb '#dddddd' lw 0.5
set title 'suspension temperature' @FL
set xlabel 'y / a' @FL
set ylabel 'Θ_s' @FL
set tics @FS
set xrange [0:40]
set logscale y
set format y '10^{%T}'
plot 'profiles_1.dat' index 14 using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#d62728' title '' noenhanced
unset multiplot

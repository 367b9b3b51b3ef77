set terminal pngcairo enhanced size 1260,1260 font 'DejaVu Sans,20' linewidth 2.0
FT = "font ',24'"; FL = "font ',20'"; FK = "font ',15'"; FS = "font ',17'"
set output 'laws.png'
load 'laws.gp'
unset output

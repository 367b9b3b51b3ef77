set terminal pngcairo enhanced size 1980,540 font 'DejaVu Sans,20' linewidth 2.0
FT = "font ',24'"; FL = "font ',20'"; FK = "font ',15'"; FS = "font ',17'"
set output 'collapse_quality.png'
load 'collapse_quality.gp'
unset output

set terminal pngcairo enhanced size 1709,1440 font 'DejaVu Sans,20' linewidth 2.0
FT = "font ',24'"; FL = "font ',20'"; FK = "font ',15'"; FS = "font ',17'"
set output 'profiles_3.png'
load 'profiles_3.gp'
unset output

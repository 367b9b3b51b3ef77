set terminal svg enhanced size 1267,345 font 'DejaVu Sans,10' background '#ffffff'
FT = "font ',12'"; FL = "font ',10'"; FK = "font ',7.5'"; FS = "font ',8.5'"
set output 'collapse_quality.svg'
load 'collapse_quality.gp'
unset output

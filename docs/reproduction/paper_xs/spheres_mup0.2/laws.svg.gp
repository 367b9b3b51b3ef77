set terminal svg enhanced size 806,806 font 'DejaVu Sans,10' background '#ffffff'
FT = "font ',12'"; FL = "font ',10'"; FK = "font ',7.5'"; FS = "font ',8.5'"
set output 'laws.svg'
load 'laws.gp'
unset output

set terminal svg enhanced size 806,614 font 'DejaVu Sans,10' background '#ffffff'
FT = "font ',12'"; FL = "font ',10'"; FK = "font ',7.5'"; FS = "font ',8.5'"
set output 'prediction_3.svg'
load 'prediction_3.gp'
unset output

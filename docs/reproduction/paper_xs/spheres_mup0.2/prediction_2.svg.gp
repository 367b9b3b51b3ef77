set terminal svg enhanced size 806,614 font 'DejaVu Sans,10' background '#ffffff'
FT = "font ',12'"; FL = "font ',10'"; FK = "font ',7.5'"; FS = "font ',8.5'"
set output 'prediction_2.svg'
load 'prediction_2.gp'
unset output

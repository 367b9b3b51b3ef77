set terminal svg enhanced size 1094,921 font 'DejaVu Sans,10' background '#ffffff'
FT = "font ',12'"; FL = "font ',10'"; FK = "font ',7.5'"; FS = "font ',8.5'"
set output 'profiles_2.svg'
load 'profiles_2.gp'
unset output

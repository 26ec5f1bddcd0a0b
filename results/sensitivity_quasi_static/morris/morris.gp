# Morris screening per output: mean absolute elementary effect mu* and its standard deviation sigma;
# data: morris.csv. Rerun: gnuplot morris.gp
set datafile separator ','
set key off
set grid
set xlabel 'mu*'
set ylabel 'sigma'
set tics font ',8'
set title font ',10'
set offsets graph 0, graph 0.35, graph 0.1, 0
set terminal pngcairo size 1200,720 enhanced font 'Sans,11'
set output "morris.png"
set termoption noenhanced
set multiplot layout 2,2 rowsfirst title "Problem 1 optimum, fitted downward diaphragm, 17 parameters +-5 %: mu* against sigma (per unit of the factor's range)"
set title "min_fail_safe_margin_N"
plot 'morris.csv' skip 1 using ($1 == 0 ? $6 : 1/0):7 with points pt 7 ps 1 lc rgb '#1f77b4' notitle, '' skip 1 using ($1 == 0 ? $6 : 1/0):7:4 with labels offset 0.5,0.5 left font ',7' notitle
set title "peak_motor_current_engaging_A"
plot 'morris.csv' skip 1 using ($1 == 1 ? $6 : 1/0):7 with points pt 7 ps 1 lc rgb '#1f77b4' notitle, '' skip 1 using ($1 == 1 ? $6 : 1/0):7:4 with labels offset 0.5,0.5 left font ',7' notitle
set title "peak_motor_torque_engaging_Nm"
plot 'morris.csv' skip 1 using ($1 == 2 ? $6 : 1/0):7 with points pt 7 ps 1 lc rgb '#1f77b4' notitle, '' skip 1 using ($1 == 2 ? $6 : 1/0):7:4 with labels offset 0.5,0.5 left font ',7' notitle
set title "motor_angle_at_target_rad"
plot 'morris.csv' skip 1 using ($1 == 3 ? $6 : 1/0):7 with points pt 7 ps 1 lc rgb '#1f77b4' notitle, '' skip 1 using ($1 == 3 ? $6 : 1/0):7:4 with labels offset 0.5,0.5 left font ',7' notitle
unset multiplot

set output
set terminal svg size 1200,720 enhanced font 'Sans,11' background rgb 'white'
set output "morris.svg"
set termoption noenhanced
set multiplot layout 2,2 rowsfirst title "Problem 1 optimum, fitted downward diaphragm, 17 parameters +-5 %: mu* against sigma (per unit of the factor's range)"
set title "min_fail_safe_margin_N"
plot 'morris.csv' skip 1 using ($1 == 0 ? $6 : 1/0):7 with points pt 7 ps 1 lc rgb '#1f77b4' notitle, '' skip 1 using ($1 == 0 ? $6 : 1/0):7:4 with labels offset 0.5,0.5 left font ',7' notitle
set title "peak_motor_current_engaging_A"
plot 'morris.csv' skip 1 using ($1 == 1 ? $6 : 1/0):7 with points pt 7 ps 1 lc rgb '#1f77b4' notitle, '' skip 1 using ($1 == 1 ? $6 : 1/0):7:4 with labels offset 0.5,0.5 left font ',7' notitle
set title "peak_motor_torque_engaging_Nm"
plot 'morris.csv' skip 1 using ($1 == 2 ? $6 : 1/0):7 with points pt 7 ps 1 lc rgb '#1f77b4' notitle, '' skip 1 using ($1 == 2 ? $6 : 1/0):7:4 with labels offset 0.5,0.5 left font ',7' notitle
set title "motor_angle_at_target_rad"
plot 'morris.csv' skip 1 using ($1 == 3 ? $6 : 1/0):7 with points pt 7 ps 1 lc rgb '#1f77b4' notitle, '' skip 1 using ($1 == 3 ? $6 : 1/0):7:4 with labels offset 0.5,0.5 left font ',7' notitle
unset multiplot

set output

# Empirical CDF of each output; data: cdf.csv. Rerun: gnuplot cdf.gp
set datafile separator ','
set key off
set ylabel 'F [1]'
set yrange [0:1]
set tics font ',8'
set terminal pngcairo size 1350,990 enhanced font 'Sans,11'
set output "cdf.png"
set termoption noenhanced
set multiplot layout 3,3 rowsfirst title "Problem 1 optimum, fitted downward diaphragm: fit covariance and tolerances: empirical CDFs of 4000 samples (dashed: limits)"
unset arrow
set arrow from 0, graph 0 to 0, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 50, graph 0 to 50, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set xlabel "min_fail_safe_margin_N"
plot 'cdf.csv' skip 1 using ($1 == 0 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 8, graph 0 to 8, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set xlabel "peak_motor_current_engaging_A"
plot 'cdf.csv' skip 1 using ($1 == 1 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset arrow
set xlabel "peak_motor_torque_engaging_Nm"
plot 'cdf.csv' skip 1 using ($1 == 2 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 100, graph 0 to 100, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set xlabel "min_spring_force_N"
plot 'cdf.csv' skip 1 using ($1 == 3 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 40, graph 0 to 40, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set xlabel "motor_angle_at_target_rad"
plot 'cdf.csv' skip 1 using ($1 == 4 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 0.44, graph 0 to 0.44, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set xlabel "step.t90_s"
plot 'cdf.csv' skip 1 using ($1 == 5 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 8, graph 0 to 8, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set xlabel "step.peak_current_A"
plot 'cdf.csv' skip 1 using ($1 == 6 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset multiplot

set output
set terminal svg size 1350,990 enhanced font 'Sans,11' background rgb 'white'
set output "cdf.svg"
set termoption noenhanced
set multiplot layout 3,3 rowsfirst title "Problem 1 optimum, fitted downward diaphragm: fit covariance and tolerances: empirical CDFs of 4000 samples (dashed: limits)"
unset arrow
set arrow from 0, graph 0 to 0, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 50, graph 0 to 50, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set xlabel "min_fail_safe_margin_N"
plot 'cdf.csv' skip 1 using ($1 == 0 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 8, graph 0 to 8, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set xlabel "peak_motor_current_engaging_A"
plot 'cdf.csv' skip 1 using ($1 == 1 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset arrow
set xlabel "peak_motor_torque_engaging_Nm"
plot 'cdf.csv' skip 1 using ($1 == 2 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 100, graph 0 to 100, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set xlabel "min_spring_force_N"
plot 'cdf.csv' skip 1 using ($1 == 3 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 40, graph 0 to 40, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set xlabel "motor_angle_at_target_rad"
plot 'cdf.csv' skip 1 using ($1 == 4 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 0.44, graph 0 to 0.44, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set xlabel "step.t90_s"
plot 'cdf.csv' skip 1 using ($1 == 5 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 8, graph 0 to 8, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set xlabel "step.peak_current_A"
plot 'cdf.csv' skip 1 using ($1 == 6 ? $3 : 1/0):4 with steps lw 2 lc rgb '#1f77b4' notitle
unset multiplot

set output

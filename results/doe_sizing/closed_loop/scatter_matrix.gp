# Scatter matrix: each output (row) over each factor (column); data: cases.csv (failed cases have
# empty outputs and are not drawn). Rerun: gnuplot scatter_matrix.gp
# Cases 0 .. last_case are drawn (cases.csv has them all).
last_case = 255
set datafile separator ','
set key off
set tics font ',8'
set xtics rotate by 30 right
# The drawn cases' factor and output columns, read once as text into $drawn; each panel draws from it.
set table $drawn separator comma
plot 'cases.csv' skip 1 every ::0::last_case using (strcol(2)):(strcol(3)):(strcol(4)):(strcol(5)):(strcol(6)):(strcol(7)):(strcol(8)):(strcol(9)):(strcol(10)):(strcol(11)):(strcol(12)):(strcol(13)):(strcol(14)) with table
unset table
set terminal pngcairo size 1800,1610 enhanced font 'Sans,11'
set output "scatter_matrix.png"
set termoption noenhanced
set multiplot layout 7,6 rowsfirst title "Spring and lever sizing, 0 -> 3000 N step in closed loop (Latin hypercube, 256 cases)"
unset xlabel
set ylabel "step3000.t90_s"
plot $drawn using 1:7 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 2:7 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 3:7 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 4:7 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 5:7 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 6:7 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
set ylabel "step3000.peak_electrical_power_W"
plot $drawn using 1:8 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 2:8 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 3:8 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 4:8 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 5:8 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 6:8 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
set ylabel "step3000.peak_mechanical_power_W"
plot $drawn using 1:9 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 2:9 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 3:9 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 4:9 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 5:9 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 6:9 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
set ylabel "step3000.energy_J"
plot $drawn using 1:10 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 2:10 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 3:10 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 4:10 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 5:10 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 6:10 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
set ylabel "step3000.itae_normal_force_N_s2"
plot $drawn using 1:11 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 2:11 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 3:11 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 4:11 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 5:11 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 6:11 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
set ylabel "step3000.overshoot_1"
plot $drawn using 1:12 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 2:12 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 3:12 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 4:12 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 5:12 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 6:12 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
set xlabel "spring.preload_N"
set ylabel "min_fail_safe_margin_N"
plot $drawn using 1:13 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
set xlabel "spring.stiffness_N_m"
unset ylabel
plot $drawn using 2:13 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
set xlabel "lever.slider_arm_m"
unset ylabel
plot $drawn using 3:13 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
set xlabel "lever.piston_arm_m"
unset ylabel
plot $drawn using 4:13 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
set xlabel "lever.spring_pivot_distance_m"
unset ylabel
plot $drawn using 5:13 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
set xlabel "lever.spring_attachment_arm_m"
unset ylabel
plot $drawn using 6:13 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset multiplot

set output
set terminal svg size 1800,1610 enhanced font 'Sans,11' background rgb 'white'
set output "scatter_matrix.svg"
set termoption noenhanced
set multiplot layout 7,6 rowsfirst title "Spring and lever sizing, 0 -> 3000 N step in closed loop (Latin hypercube, 256 cases)"
unset xlabel
set ylabel "step3000.t90_s"
plot $drawn using 1:7 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 2:7 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 3:7 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 4:7 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 5:7 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 6:7 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
set ylabel "step3000.peak_electrical_power_W"
plot $drawn using 1:8 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 2:8 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 3:8 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 4:8 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 5:8 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 6:8 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
set ylabel "step3000.peak_mechanical_power_W"
plot $drawn using 1:9 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 2:9 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 3:9 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 4:9 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 5:9 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 6:9 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
set ylabel "step3000.energy_J"
plot $drawn using 1:10 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 2:10 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 3:10 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 4:10 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 5:10 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 6:10 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
set ylabel "step3000.itae_normal_force_N_s2"
plot $drawn using 1:11 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 2:11 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 3:11 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 4:11 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 5:11 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 6:11 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
set ylabel "step3000.overshoot_1"
plot $drawn using 1:12 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 2:12 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 3:12 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 4:12 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 5:12 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset xlabel
unset ylabel
plot $drawn using 6:12 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
set xlabel "spring.preload_N"
set ylabel "min_fail_safe_margin_N"
plot $drawn using 1:13 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
set xlabel "spring.stiffness_N_m"
unset ylabel
plot $drawn using 2:13 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
set xlabel "lever.slider_arm_m"
unset ylabel
plot $drawn using 3:13 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
set xlabel "lever.piston_arm_m"
unset ylabel
plot $drawn using 4:13 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
set xlabel "lever.spring_pivot_distance_m"
unset ylabel
plot $drawn using 5:13 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
set xlabel "lever.spring_attachment_arm_m"
unset ylabel
plot $drawn using 6:13 with points pt 5 ps 0.25 lc rgb '#1f77b4' notitle
unset multiplot

set output

# Main effects: per output, the mean over the done cases in each bin of each factor, drawn over the
# bin centre as a fraction of the factor's range (0 = from, 1 = to); data: main_effects.csv.
# Rerun: gnuplot main_effects.gp
set datafile separator ','
set key outside right top font ',8'
set xlabel 'position in the factor range [1]'
set xrange [0:1]
set tics font ',8'
set terminal pngcairo size 1560,1140 enhanced font 'Sans,11'
set output "main_effects.png"
set termoption noenhanced
set multiplot layout 3,3 rowsfirst title "Spring and lever sizing, quasi-static figures (Sobol, 4096 cases): main effects (mean over bins of each factor)"
set title "min_fail_safe_margin_N"
plot 'main_effects.csv' skip 1 using 3:20 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:27 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:34 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:41 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:48 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:55 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
set title "peak_motor_current_engaging_A"
plot 'main_effects.csv' skip 1 using 3:21 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:28 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:35 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:42 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:49 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:56 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
set title "peak_motor_torque_engaging_Nm"
plot 'main_effects.csv' skip 1 using 3:22 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:29 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:36 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:43 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:50 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:57 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
set title "cycle_energy_J"
plot 'main_effects.csv' skip 1 using 3:23 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:30 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:37 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:44 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:51 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:58 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
set title "min_spring_force_N"
plot 'main_effects.csv' skip 1 using 3:24 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:31 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:38 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:45 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:52 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:59 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
set title "motor_angle_at_target_rad"
plot 'main_effects.csv' skip 1 using 3:25 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:32 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:39 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:46 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:53 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:60 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
set title "aiding_force_N"
plot 'main_effects.csv' skip 1 using 3:26 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:33 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:40 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:47 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:54 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:61 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
unset multiplot

set output
set terminal svg size 1560,1140 enhanced font 'Sans,11' background rgb 'white'
set output "main_effects.svg"
set termoption noenhanced
set multiplot layout 3,3 rowsfirst title "Spring and lever sizing, quasi-static figures (Sobol, 4096 cases): main effects (mean over bins of each factor)"
set title "min_fail_safe_margin_N"
plot 'main_effects.csv' skip 1 using 3:20 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:27 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:34 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:41 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:48 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:55 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
set title "peak_motor_current_engaging_A"
plot 'main_effects.csv' skip 1 using 3:21 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:28 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:35 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:42 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:49 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:56 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
set title "peak_motor_torque_engaging_Nm"
plot 'main_effects.csv' skip 1 using 3:22 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:29 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:36 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:43 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:50 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:57 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
set title "cycle_energy_J"
plot 'main_effects.csv' skip 1 using 3:23 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:30 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:37 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:44 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:51 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:58 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
set title "min_spring_force_N"
plot 'main_effects.csv' skip 1 using 3:24 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:31 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:38 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:45 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:52 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:59 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
set title "motor_angle_at_target_rad"
plot 'main_effects.csv' skip 1 using 3:25 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:32 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:39 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:46 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:53 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:60 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
set title "aiding_force_N"
plot 'main_effects.csv' skip 1 using 3:26 with linespoints pt 7 ps 0.6 title "spring.preload_N", \
     'main_effects.csv' skip 1 using 6:33 with linespoints pt 7 ps 0.6 title "spring.stiffness_N_m", \
     'main_effects.csv' skip 1 using 9:40 with linespoints pt 7 ps 0.6 title "lever.slider_arm_m", \
     'main_effects.csv' skip 1 using 12:47 with linespoints pt 7 ps 0.6 title "lever.piston_arm_m", \
     'main_effects.csv' skip 1 using 15:54 with linespoints pt 7 ps 0.6 title "lever.spring_pivot_distance_m", \
     'main_effects.csv' skip 1 using 18:61 with linespoints pt 7 ps 0.6 title "lever.spring_attachment_arm_m"
unset multiplot

set output

# Fig. 21 panels from upshift.csv. Rerun: gnuplot fig21.gp
set datafile separator ','
set grid
set key top right font ',8'
set arrow from 0.1, graph 0 to 0.1, graph 1 nohead dt 3 lc rgb 'gray'
set terminal pngcairo size 1200,1400 enhanced font 'Sans,11'
set output "fig21.png"
set multiplot layout 4,2 title "1st -> 2nd upshift at 25 % throttle, dynamic actuators, clutch law (27) (Fig. 21)" noenhanced
set title "(a) motor position" noenhanced
set ylabel "motor angle [rad]" noenhanced
unset xlabel
plot "upshift.csv" using "time_s":"motor_angle_command_1_rad" with lines dt 2 lc rgb '#d62728' title "command 1 (offgoing)", \
     '' using "time_s":"motor_angle_1_rad" with lines lw 2 lc rgb '#d62728' title "motor 1", \
     '' using "time_s":"motor_angle_command_2_rad" with lines dt 2 lc rgb '#1f77b4' title "command 2 (oncoming)", \
     '' using "time_s":"motor_angle_2_rad" with lines lw 2 lc rgb '#1f77b4' title "motor 2"
set title "(b) motor current" noenhanced
set ylabel "current [A]" noenhanced
unset xlabel
plot "upshift.csv" using "time_s":"motor_current_1_A" with lines lw 2 lc rgb '#d62728' title "motor 1", \
     '' using "time_s":"motor_current_2_A" with lines lw 2 lc rgb '#1f77b4' title "motor 2"
set title "(c) motor speed" noenhanced
set ylabel "motor speed [rad/s]" noenhanced
unset xlabel
plot "upshift.csv" using "time_s":"motor_speed_1_rad_per_s" with lines lw 2 lc rgb '#d62728' title "motor 1", \
     '' using "time_s":"motor_speed_2_rad_per_s" with lines lw 2 lc rgb '#1f77b4' title "motor 2"
set title "(d) clutch normal force" noenhanced
set ylabel "normal force [N]" noenhanced
unset xlabel
plot "upshift.csv" using "time_s":"normal_force_target_1_N" with lines dt 2 lc rgb '#d62728' title "target 1", \
     '' using "time_s":"normal_force_1_N" with lines lw 2 lc rgb '#d62728' title "clutch 1", \
     '' using "time_s":"normal_force_target_2_N" with lines dt 2 lc rgb '#1f77b4' title "target 2", \
     '' using "time_s":"normal_force_2_N" with lines lw 2 lc rgb '#1f77b4' title "clutch 2"
set title "(e) engine speed" noenhanced
set ylabel "speed [rad/s]" noenhanced
unset xlabel
plot "upshift.csv" using "time_s":"engine_speed_rad_per_s" with lines lw 2 lc rgb 'black' title "engine", \
     '' using "time_s":"first_gear_input_speed_rad_per_s" with lines dt 2 lc rgb '#d62728' title "1st-gear input (r1 x final drive)", \
     '' using "time_s":"second_gear_input_speed_rad_per_s" with lines dt 2 lc rgb '#1f77b4' title "2nd-gear input (r2 x final drive)"
set title "(f) engine and clutch torque" noenhanced
set ylabel "torque [N m]" noenhanced
set xlabel 'time [s]'
plot "upshift.csv" using "time_s":"engine_torque_Nm" with lines lw 2 lc rgb 'black' title "engine Te", \
     '' using "time_s":"clutch_torque_1_Nm" with lines lc rgb '#d62728' title "clutch 1", \
     '' using "time_s":"clutch_torque_2_Nm" with lines lc rgb '#1f77b4' title "clutch 2"
set title "(g) transmission output torque" noenhanced
set ylabel "Tg [N m]" noenhanced
set xlabel 'time [s]'
plot "upshift.csv" using "time_s":"output_torque_Nm" with lines lw 2 lc rgb 'black' title "Tg"
unset multiplot

set output
set terminal svg size 1200,1400 enhanced font 'Sans,11' background rgb 'white'
set output "fig21.svg"
set multiplot layout 4,2 title "1st -> 2nd upshift at 25 % throttle, dynamic actuators, clutch law (27) (Fig. 21)" noenhanced
set title "(a) motor position" noenhanced
set ylabel "motor angle [rad]" noenhanced
unset xlabel
plot "upshift.csv" using "time_s":"motor_angle_command_1_rad" with lines dt 2 lc rgb '#d62728' title "command 1 (offgoing)", \
     '' using "time_s":"motor_angle_1_rad" with lines lw 2 lc rgb '#d62728' title "motor 1", \
     '' using "time_s":"motor_angle_command_2_rad" with lines dt 2 lc rgb '#1f77b4' title "command 2 (oncoming)", \
     '' using "time_s":"motor_angle_2_rad" with lines lw 2 lc rgb '#1f77b4' title "motor 2"
set title "(b) motor current" noenhanced
set ylabel "current [A]" noenhanced
unset xlabel
plot "upshift.csv" using "time_s":"motor_current_1_A" with lines lw 2 lc rgb '#d62728' title "motor 1", \
     '' using "time_s":"motor_current_2_A" with lines lw 2 lc rgb '#1f77b4' title "motor 2"
set title "(c) motor speed" noenhanced
set ylabel "motor speed [rad/s]" noenhanced
unset xlabel
plot "upshift.csv" using "time_s":"motor_speed_1_rad_per_s" with lines lw 2 lc rgb '#d62728' title "motor 1", \
     '' using "time_s":"motor_speed_2_rad_per_s" with lines lw 2 lc rgb '#1f77b4' title "motor 2"
set title "(d) clutch normal force" noenhanced
set ylabel "normal force [N]" noenhanced
unset xlabel
plot "upshift.csv" using "time_s":"normal_force_target_1_N" with lines dt 2 lc rgb '#d62728' title "target 1", \
     '' using "time_s":"normal_force_1_N" with lines lw 2 lc rgb '#d62728' title "clutch 1", \
     '' using "time_s":"normal_force_target_2_N" with lines dt 2 lc rgb '#1f77b4' title "target 2", \
     '' using "time_s":"normal_force_2_N" with lines lw 2 lc rgb '#1f77b4' title "clutch 2"
set title "(e) engine speed" noenhanced
set ylabel "speed [rad/s]" noenhanced
unset xlabel
plot "upshift.csv" using "time_s":"engine_speed_rad_per_s" with lines lw 2 lc rgb 'black' title "engine", \
     '' using "time_s":"first_gear_input_speed_rad_per_s" with lines dt 2 lc rgb '#d62728' title "1st-gear input (r1 x final drive)", \
     '' using "time_s":"second_gear_input_speed_rad_per_s" with lines dt 2 lc rgb '#1f77b4' title "2nd-gear input (r2 x final drive)"
set title "(f) engine and clutch torque" noenhanced
set ylabel "torque [N m]" noenhanced
set xlabel 'time [s]'
plot "upshift.csv" using "time_s":"engine_torque_Nm" with lines lw 2 lc rgb 'black' title "engine Te", \
     '' using "time_s":"clutch_torque_1_Nm" with lines lc rgb '#d62728' title "clutch 1", \
     '' using "time_s":"clutch_torque_2_Nm" with lines lc rgb '#1f77b4' title "clutch 2"
set title "(g) transmission output torque" noenhanced
set ylabel "Tg [N m]" noenhanced
set xlabel 'time [s]'
plot "upshift.csv" using "time_s":"output_torque_Nm" with lines lw 2 lc rgb 'black' title "Tg"
unset multiplot

set output

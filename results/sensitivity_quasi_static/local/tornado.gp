# Tornado plot: per output, each factor's elasticity d ln y / d ln p (largest on top); data: tornado.csv.
# Rerun: gnuplot tornado.gp
set datafile separator ','
set key off
set xzeroaxis
set grid x
set xlabel 'd ln y / d ln p [1]'
set tics font ',8'
set title font ',10'
set terminal pngcairo size 1440,720 enhanced font 'Sans,11'
set output "tornado.png"
set termoption noenhanced
set multiplot layout 2,3 rowsfirst title "Problem 1 optimum, fitted downward diaphragm, local: d ln y / d ln p at the design"
set title "min_fail_safe_margin_N"
plot 'tornado.csv' skip 1 using ($1 == 0 ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle
set title "peak_motor_current_engaging_A"
plot 'tornado.csv' skip 1 using ($1 == 1 ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle
set title "peak_motor_torque_engaging_Nm"
plot 'tornado.csv' skip 1 using ($1 == 2 ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle
set title "min_spring_force_N"
plot 'tornado.csv' skip 1 using ($1 == 3 ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle
set title "motor_angle_at_target_rad"
plot 'tornado.csv' skip 1 using ($1 == 4 ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle
set title "cycle_energy_J"
plot 'tornado.csv' skip 1 using ($1 == 5 ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle
unset multiplot

set output
set terminal svg size 1440,720 enhanced font 'Sans,11' background rgb 'white'
set output "tornado.svg"
set termoption noenhanced
set multiplot layout 2,3 rowsfirst title "Problem 1 optimum, fitted downward diaphragm, local: d ln y / d ln p at the design"
set title "min_fail_safe_margin_N"
plot 'tornado.csv' skip 1 using ($1 == 0 ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle
set title "peak_motor_current_engaging_A"
plot 'tornado.csv' skip 1 using ($1 == 1 ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle
set title "peak_motor_torque_engaging_Nm"
plot 'tornado.csv' skip 1 using ($1 == 2 ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle
set title "min_spring_force_N"
plot 'tornado.csv' skip 1 using ($1 == 3 ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle
set title "motor_angle_at_target_rad"
plot 'tornado.csv' skip 1 using ($1 == 4 ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle
set title "cycle_energy_J"
plot 'tornado.csv' skip 1 using ($1 == 5 ? $5 / 2 : 1/0):3:(abs($5) / 2):(0.35):ytic(4) with boxxyerror fs solid 0.6 lc rgb '#1f77b4' notitle
unset multiplot

set output

# Sobol first-order and total indices per output with bootstrap intervals; data: indices.csv.
# Rerun: gnuplot indices.gp
set datafile separator ','
set key off
set yrange [-0.05:1.05]
set grid y
set xrange [-0.6:6.6]
set tics font ',8'
set title font ',10'
set lmargin 14
set xtics ("spring.preload" 0, "spring.stiffness" 1, "lever.spring_attachment_arm" 2, "lever.piston_arm" 3, "lever.spring_pivot_distance" 4, "lever.slider_arm" 5, "diaphragm.piston_force_scale" 6) rotate by 30 right
set terminal pngcairo size 1440,720 enhanced font 'Sans,11'
set output "indices.png"
set termoption noenhanced
set multiplot layout 2,3 rowsfirst title "Problem 1 optimum, fitted downward diaphragm: Sobol indices, first order (blue) and total (orange), 95 % bootstrap intervals"
set title "min_fail_safe_margin_N"
plot 'indices.csv' skip 1 using ($1 == 0 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 0 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 0 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 0 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
set title "peak_motor_current_engaging_A"
plot 'indices.csv' skip 1 using ($1 == 1 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 1 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 1 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 1 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
set title "peak_motor_torque_engaging_Nm"
plot 'indices.csv' skip 1 using ($1 == 2 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 2 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 2 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 2 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
set title "min_spring_force_N"
plot 'indices.csv' skip 1 using ($1 == 3 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 3 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 3 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 3 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
set title "motor_angle_at_target_rad"
plot 'indices.csv' skip 1 using ($1 == 4 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 4 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 4 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 4 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
set title "cycle_energy_J"
plot 'indices.csv' skip 1 using ($1 == 5 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 5 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 5 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 5 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
unset multiplot

set output
set terminal svg size 1440,720 enhanced font 'Sans,11' background rgb 'white'
set output "indices.svg"
set termoption noenhanced
set multiplot layout 2,3 rowsfirst title "Problem 1 optimum, fitted downward diaphragm: Sobol indices, first order (blue) and total (orange), 95 % bootstrap intervals"
set title "min_fail_safe_margin_N"
plot 'indices.csv' skip 1 using ($1 == 0 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 0 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 0 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 0 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
set title "peak_motor_current_engaging_A"
plot 'indices.csv' skip 1 using ($1 == 1 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 1 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 1 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 1 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
set title "peak_motor_torque_engaging_Nm"
plot 'indices.csv' skip 1 using ($1 == 2 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 2 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 2 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 2 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
set title "min_spring_force_N"
plot 'indices.csv' skip 1 using ($1 == 3 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 3 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 3 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 3 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
set title "motor_angle_at_target_rad"
plot 'indices.csv' skip 1 using ($1 == 4 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 4 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 4 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 4 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
set title "cycle_energy_J"
plot 'indices.csv' skip 1 using ($1 == 5 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 5 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 5 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 5 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
unset multiplot

set output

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
set xtics ("motor.torque_constant" 0, "motor.coil_resistance" 1, "motor.coil_inductance" 2, "motor.viscous_friction" 3, "screw.kinetic_friction" 4, "controller.position_gain" 5, "controller.current_gain" 6) rotate by 30 right
set terminal pngcairo size 1150,650 enhanced font 'Sans,11'
set output "indices.png"
set termoption noenhanced
set multiplot layout 1,2 rowsfirst title "0 -> 3000 N step, Problem 1 optimum (fitted diaphragm): Sobol indices, first order (blue) and total (orange), 95 % bootstrap intervals"
set title "step.t90_s"
plot 'indices.csv' skip 1 using ($1 == 0 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 0 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 0 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 0 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
set title "step.peak_current_A"
plot 'indices.csv' skip 1 using ($1 == 1 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 1 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 1 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 1 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
unset multiplot

set output
set terminal svg size 1150,650 enhanced font 'Sans,11' background rgb 'white'
set output "indices.svg"
set termoption noenhanced
set multiplot layout 1,2 rowsfirst title "0 -> 3000 N step, Problem 1 optimum (fitted diaphragm): Sobol indices, first order (blue) and total (orange), 95 % bootstrap intervals"
set title "step.t90_s"
plot 'indices.csv' skip 1 using ($1 == 0 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 0 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 0 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 0 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
set title "step.peak_current_A"
plot 'indices.csv' skip 1 using ($1 == 1 ? $3 - 0.18 : 1/0):5:(0.34) with boxes fs solid 0.7 lc rgb '#1f77b4' notitle, \
     '' skip 1 using ($1 == 1 ? $3 - 0.18 : 1/0):5:6:7 with yerrorbars pt 0 lc rgb 'black' notitle, \
     '' skip 1 using ($1 == 1 ? $3 + 0.18 : 1/0):8:(0.34) with boxes fs solid 0.7 lc rgb '#ff7f0e' notitle, \
     '' skip 1 using ($1 == 1 ? $3 + 0.18 : 1/0):8:9:10 with yerrorbars pt 0 lc rgb 'black' notitle
unset multiplot

set output

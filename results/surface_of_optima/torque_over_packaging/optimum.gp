# The objective at the optimum of every cell (one optimisation per cell); infeasible cells grey
# with a cross, failed cells black. Data: cells.csv (column 7 status_code_1: 0 optimal,
# 1 feasible not converged, 2 infeasible, 3 failed; column 9 the objective). Rerun: gnuplot optimum.gp
set datafile separator ','
dx2 = 1
dy2 = 0.002
set xrange [11:49]
set yrange [0:0.076]
set style fill solid 1.0 noborder
set tics out
set terminal pngcairo size 900,800 enhanced font 'Sans,11'
set output "optimum.png"
set termoption noenhanced
set xlabel "constraint.stroke.bound_rad"
set ylabel "constraint.preload_deflection.bound_m"
set title "Least peak engaging motor torque (upward diaphragm, Fn = 3000 N)" . "\n" . "peak |motor_torque_engaging_Nm| over the engagement travel [Nm] at the optimum of each cell"
set cblabel "objective_Nm"
set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')
set bmargin 6
set key at screen 0.5, screen 0.015 center bottom horizontal
plot 'cells.csv' skip 1 using 4:5:(dx2):(dy2):($7 <= 1 ? $9 : NaN) with boxxyerror lc palette notitle, \
     'cells.csv' skip 1 using ($7 == 2 ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#c8c8c8' title "infeasible (38 cells)", \
     'cells.csv' skip 1 using ($7 == 2 ? $4 : NaN):5 with points pt 2 ps 1.2 lc rgb '#505050' notitle, \
     'cells.csv' skip 1 using ($7 == 3 ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb 'black' notitle, \
     'cells.csv' skip 1 using ($7 == 1 ? $4 : NaN):5 with points pt 6 ps 2 lc rgb 'red' notitle, \
     'cells.csv' skip 1 using 4:5:($7 <= 1 ? sprintf('%.3g', $9) : '') with labels font ',8' tc rgb 'white' notitle

set output
set terminal svg size 900,800 enhanced font 'Sans,11' background rgb 'white'
set output "optimum.svg"
set termoption noenhanced
set xlabel "constraint.stroke.bound_rad"
set ylabel "constraint.preload_deflection.bound_m"
set title "Least peak engaging motor torque (upward diaphragm, Fn = 3000 N)" . "\n" . "peak |motor_torque_engaging_Nm| over the engagement travel [Nm] at the optimum of each cell"
set cblabel "objective_Nm"
set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')
set bmargin 6
set key at screen 0.5, screen 0.015 center bottom horizontal
plot 'cells.csv' skip 1 using 4:5:(dx2):(dy2):($7 <= 1 ? $9 : NaN) with boxxyerror lc palette notitle, \
     'cells.csv' skip 1 using ($7 == 2 ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#c8c8c8' title "infeasible (38 cells)", \
     'cells.csv' skip 1 using ($7 == 2 ? $4 : NaN):5 with points pt 2 ps 1.2 lc rgb '#505050' notitle, \
     'cells.csv' skip 1 using ($7 == 3 ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb 'black' notitle, \
     'cells.csv' skip 1 using ($7 == 1 ? $4 : NaN):5 with points pt 6 ps 2 lc rgb 'red' notitle, \
     'cells.csv' skip 1 using 4:5:($7 <= 1 ? sprintf('%.3g', $9) : '') with labels font ',8' tc rgb 'white' notitle

set output

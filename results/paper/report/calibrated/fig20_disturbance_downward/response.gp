# Closed-loop responses; data: trajectory_*.csv (column names carry units). Rerun: gnuplot response.gp
set datafile separator ','
set key autotitle columnhead
set key bottom right
set grid
set xlabel 'time_s' noenhanced
set terminal pngcairo size 1200,850 enhanced font 'Sans,11'
set output "response.png"
set multiplot layout 2,2 title "Fig. 20: 15 N disturbance at 6 s holding 1.6 mm, downward diaphragm" noenhanced
set title "Normal force" noenhanced
set ylabel "normal_force_N" noenhanced
plot "trajectory_force-aided.csv" using 1:11 with lines lw 2 title "force-aided", \
     "trajectory_existing.csv" using 1:11 with lines lw 2 title "existing"
set title "Piston travel" noenhanced
set ylabel "piston_travel_mm" noenhanced
plot "trajectory_force-aided.csv" using 1:($10*1000) with lines lw 2 title "force-aided", \
     "trajectory_existing.csv" using 1:($10*1000) with lines lw 2 title "existing"
set title "Motor current" noenhanced
set ylabel "current_A" noenhanced
plot "trajectory_force-aided.csv" using 1:4 with lines lw 2 title "force-aided", \
     "trajectory_existing.csv" using 1:4 with lines lw 2 title "existing"
set title "Motor torque" noenhanced
set ylabel "motor_torque_Nm" noenhanced
plot "trajectory_force-aided.csv" using 1:15 with lines lw 2 title "force-aided", \
     "trajectory_existing.csv" using 1:15 with lines lw 2 title "existing"
unset multiplot

set output
set terminal svg size 1200,850 enhanced font 'Sans,11' background rgb 'white'
set output "response.svg"
set multiplot layout 2,2 title "Fig. 20: 15 N disturbance at 6 s holding 1.6 mm, downward diaphragm" noenhanced
set title "Normal force" noenhanced
set ylabel "normal_force_N" noenhanced
plot "trajectory_force-aided.csv" using 1:11 with lines lw 2 title "force-aided", \
     "trajectory_existing.csv" using 1:11 with lines lw 2 title "existing"
set title "Piston travel" noenhanced
set ylabel "piston_travel_mm" noenhanced
plot "trajectory_force-aided.csv" using 1:($10*1000) with lines lw 2 title "force-aided", \
     "trajectory_existing.csv" using 1:($10*1000) with lines lw 2 title "existing"
set title "Motor current" noenhanced
set ylabel "current_A" noenhanced
plot "trajectory_force-aided.csv" using 1:4 with lines lw 2 title "force-aided", \
     "trajectory_existing.csv" using 1:4 with lines lw 2 title "existing"
set title "Motor torque" noenhanced
set ylabel "motor_torque_Nm" noenhanced
plot "trajectory_force-aided.csv" using 1:15 with lines lw 2 title "force-aided", \
     "trajectory_existing.csv" using 1:15 with lines lw 2 title "existing"
unset multiplot

set output

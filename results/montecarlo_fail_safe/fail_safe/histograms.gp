# Histograms of each output over the done samples; data: histograms.csv. Rerun: gnuplot histograms.gp
set datafile separator ','
set key off
set ylabel 'density [1/unit]'
set tics font ',8'
set style fill solid 0.5
set terminal pngcairo size 1350,990 enhanced font 'Sans,11'
set output "histograms.png"
set termoption noenhanced
set multiplot layout 3,3 rowsfirst title "Problem 1 optimum, fitted downward diaphragm: fit covariance and tolerances: histograms of 4000 samples (dashed: limits, dotted: nominal)"
unset arrow
set arrow from 0, graph 0 to 0, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 50, graph 0 to 50, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 49.017197728764017, graph 0 to 49.017197728764017, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "min_fail_safe_margin_N"
plot 'histograms.csv' skip 1 using ($1 == 0 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 8, graph 0 to 8, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 1.9355382173297919, graph 0 to 1.9355382173297919, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "peak_motor_current_engaging_A"
plot 'histograms.csv' skip 1 using ($1 == 1 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 0.25355550647020275, graph 0 to 0.25355550647020275, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "peak_motor_torque_engaging_Nm"
plot 'histograms.csv' skip 1 using ($1 == 2 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 100, graph 0 to 100, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 7950.7096566638565, graph 0 to 7950.7096566638565, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "min_spring_force_N"
plot 'histograms.csv' skip 1 using ($1 == 3 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 40, graph 0 to 40, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 39.9999999993233, graph 0 to 39.9999999993233, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "motor_angle_at_target_rad"
plot 'histograms.csv' skip 1 using ($1 == 4 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 0.44, graph 0 to 0.44, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 0.43619727196832009, graph 0 to 0.43619727196832009, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "step.t90_s"
plot 'histograms.csv' skip 1 using ($1 == 5 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 8, graph 0 to 8, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 7.0267153660548427, graph 0 to 7.0267153660548427, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "step.peak_current_A"
plot 'histograms.csv' skip 1 using ($1 == 6 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset multiplot

set output
set terminal svg size 1350,990 enhanced font 'Sans,11' background rgb 'white'
set output "histograms.svg"
set termoption noenhanced
set multiplot layout 3,3 rowsfirst title "Problem 1 optimum, fitted downward diaphragm: fit covariance and tolerances: histograms of 4000 samples (dashed: limits, dotted: nominal)"
unset arrow
set arrow from 0, graph 0 to 0, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 50, graph 0 to 50, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 49.017197728764017, graph 0 to 49.017197728764017, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "min_fail_safe_margin_N"
plot 'histograms.csv' skip 1 using ($1 == 0 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 8, graph 0 to 8, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 1.9355382173297919, graph 0 to 1.9355382173297919, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "peak_motor_current_engaging_A"
plot 'histograms.csv' skip 1 using ($1 == 1 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 0.25355550647020275, graph 0 to 0.25355550647020275, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "peak_motor_torque_engaging_Nm"
plot 'histograms.csv' skip 1 using ($1 == 2 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 100, graph 0 to 100, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 7950.7096566638565, graph 0 to 7950.7096566638565, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "min_spring_force_N"
plot 'histograms.csv' skip 1 using ($1 == 3 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 40, graph 0 to 40, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 39.9999999993233, graph 0 to 39.9999999993233, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "motor_angle_at_target_rad"
plot 'histograms.csv' skip 1 using ($1 == 4 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 0.44, graph 0 to 0.44, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 0.43619727196832009, graph 0 to 0.43619727196832009, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "step.t90_s"
plot 'histograms.csv' skip 1 using ($1 == 5 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset arrow
set arrow from 8, graph 0 to 8, graph 1 nohead front dt 2 lw 2 lc rgb '#d62728'
set arrow from 7.0267153660548427, graph 0 to 7.0267153660548427, graph 1 nohead front dt 3 lw 2 lc rgb '#2ca02c'
set xlabel "step.peak_current_A"
plot 'histograms.csv' skip 1 using ($1 == 6 ? $4 : 1/0):7:($5 - $3) with boxes fs solid 0.5 lc rgb '#1f77b4' notitle
unset multiplot

set output

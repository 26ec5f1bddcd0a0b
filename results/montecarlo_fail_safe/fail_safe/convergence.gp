# Convergence of the estimates with the number of samples N; data: convergence.csv.
# Rerun: gnuplot convergence.gp
set datafile separator ','
set key off
set logscale x 2
set autoscale xfix
set xlabel 'samples N'
set tics font ',8'
set title font ',10'
set terminal pngcairo size 1800,1320 enhanced font 'Sans,11'
set output "convergence.png"
set termoption noenhanced
set multiplot layout 4,4 rowsfirst title "Problem 1 optimum, fitted downward diaphragm: fit covariance and tolerances: estimates on the first N samples (band: mean ± 2 se; Clopper-Pearson 95 % for probabilities)"
set title "mean of min_fail_safe_margin_N"
plot 'convergence.csv' skip 1 using 1:3:4 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:2 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "mean of peak_motor_current_engaging_A"
plot 'convergence.csv' skip 1 using 1:6:7 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:5 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "mean of peak_motor_torque_engaging_Nm"
plot 'convergence.csv' skip 1 using 1:9:10 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:8 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "mean of min_spring_force_N"
plot 'convergence.csv' skip 1 using 1:12:13 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:11 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "mean of motor_angle_at_target_rad"
plot 'convergence.csv' skip 1 using 1:15:16 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:14 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "mean of step.t90_s"
plot 'convergence.csv' skip 1 using 1:18:19 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:17 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "mean of step.peak_current_A"
plot 'convergence.csv' skip 1 using 1:21:22 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:20 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "P(violate opens_unpowered)"
plot 'convergence.csv' skip 1 using 1:24:25 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:23 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
set title "P(violate fail_safe_bound_50N)"
plot 'convergence.csv' skip 1 using 1:27:28 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:26 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
set title "P(violate current_8A)"
plot 'convergence.csv' skip 1 using 1:30:31 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:29 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
set title "P(violate step_current_8A)"
plot 'convergence.csv' skip 1 using 1:33:34 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:32 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
set title "P(violate t90_440ms)"
plot 'convergence.csv' skip 1 using 1:36:37 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:35 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
set title "P(violate stroke_40rad)"
plot 'convergence.csv' skip 1 using 1:39:40 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:38 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
set title "P(violate spring_compressed_100N)"
plot 'convergence.csv' skip 1 using 1:42:43 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:41 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
unset multiplot

set output
set terminal svg size 1800,1320 enhanced font 'Sans,11' background rgb 'white'
set output "convergence.svg"
set termoption noenhanced
set multiplot layout 4,4 rowsfirst title "Problem 1 optimum, fitted downward diaphragm: fit covariance and tolerances: estimates on the first N samples (band: mean ± 2 se; Clopper-Pearson 95 % for probabilities)"
set title "mean of min_fail_safe_margin_N"
plot 'convergence.csv' skip 1 using 1:3:4 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:2 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "mean of peak_motor_current_engaging_A"
plot 'convergence.csv' skip 1 using 1:6:7 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:5 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "mean of peak_motor_torque_engaging_Nm"
plot 'convergence.csv' skip 1 using 1:9:10 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:8 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "mean of min_spring_force_N"
plot 'convergence.csv' skip 1 using 1:12:13 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:11 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "mean of motor_angle_at_target_rad"
plot 'convergence.csv' skip 1 using 1:15:16 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:14 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "mean of step.t90_s"
plot 'convergence.csv' skip 1 using 1:18:19 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:17 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "mean of step.peak_current_A"
plot 'convergence.csv' skip 1 using 1:21:22 with filledcurves fs transparent solid 0.3 lc rgb '#1f77b4' notitle, '' skip 1 using 1:20 with linespoints pt 7 ps 0.5 lc rgb '#1f77b4' notitle
set title "P(violate opens_unpowered)"
plot 'convergence.csv' skip 1 using 1:24:25 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:23 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
set title "P(violate fail_safe_bound_50N)"
plot 'convergence.csv' skip 1 using 1:27:28 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:26 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
set title "P(violate current_8A)"
plot 'convergence.csv' skip 1 using 1:30:31 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:29 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
set title "P(violate step_current_8A)"
plot 'convergence.csv' skip 1 using 1:33:34 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:32 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
set title "P(violate t90_440ms)"
plot 'convergence.csv' skip 1 using 1:36:37 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:35 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
set title "P(violate stroke_40rad)"
plot 'convergence.csv' skip 1 using 1:39:40 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:38 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
set title "P(violate spring_compressed_100N)"
plot 'convergence.csv' skip 1 using 1:42:43 with filledcurves fs transparent solid 0.3 lc rgb '#d62728' notitle, '' skip 1 using 1:41 with linespoints pt 7 ps 0.5 lc rgb '#d62728' notitle
unset multiplot

set output

# Which constraints and variable bounds are active at each cell's optimum: one colour and letter
# per distinct active set, spelt out below the plot. Data: cells.csv (column 37 active_set_label). Rerun: gnuplot active_constraints.gp
set datafile separator ','
dx2 = 1
dy2 = 0.002
set xrange [11:49]
set yrange [0:0.076]
set style fill solid 1.0 noborder
set tics out
set terminal pngcairo size 900,1098 enhanced font 'Sans,11'
set output "active_constraints.png"
set termoption noenhanced
set xlabel "constraint.stroke.bound_rad"
set ylabel "constraint.preload_deflection.bound_m"
set title "Least peak engaging motor torque (upward diaphragm, Fn = 3000 N)" . "\n" . "active constraints and bounds at the optimum of each cell"
unset key
unset colorbox
set bmargin 25
set label 1 "active in every feasible cell: stroke, preload_deflection" at character 2, character 20.8 font ',10'
set label 2 "A (3 cells): + spring_open_length, + piston_inside_slider, + spring.stiffness at upper, + lever.spring_attachment_arm at upper" at character 2, character 19.8 font ',10'
set label 3 "B (2 cells): + spring.stiffness at upper, + lever.spring_attachment_arm at upper, + lever.slider_arm at lower" at character 2, character 18.8 font ',10'
set label 4 "C (9 cells): + spring.stiffness at upper, + lever.spring_pivot_distance at upper, + lever.slider_arm at lower" at character 2, character 17.8 font ',10'
set label 5 "D (1 cells): + spring.stiffness at upper, + lever.piston_arm at lower, + lever.spring_pivot_distance at upper, + lever.slider_arm at lower" at character 2, character 16.8 font ',10'
set label 6 "E (4 cells): + spring.stiffness at upper, + lever.piston_arm at lower, + lever.spring_pivot_distance at upper" at character 2, character 15.8 font ',10'
set label 7 "F (1 cells): + spring_open_length, + spring.stiffness at upper, + lever.spring_attachment_arm at upper, + lever.slider_arm at lower" at character 2, character 14.8 font ',10'
set label 8 "G (2 cells): + fail_safe, + spring.stiffness at upper, + lever.spring_attachment_arm at upper, + lever.slider_arm at lower" at character 2, character 13.8 font ',10'
set label 9 "H (61 cells): + fail_safe, + spring.stiffness at upper, + lever.spring_pivot_distance at upper, + lever.slider_arm at lower" at character 2, character 12.8 font ',10'
set label 10 "I (4 cells): + fail_safe, + spring.stiffness at upper, + lever.piston_arm at lower, + lever.spring_pivot_distance at upper," at character 2, character 11.8 font ',10'
set label 11 "       + lever.slider_arm at lower" at character 2, character 10.8 font ',10'
set label 12 "J (16 cells): + fail_safe, + spring.stiffness at upper, + lever.piston_arm at lower, + lever.spring_pivot_distance at upper" at character 2, character 9.8 font ',10'
set label 13 "K (1 cells): + fail_safe, + piston_inside_slider, + spring.stiffness at upper, + lever.spring_attachment_arm at upper" at character 2, character 8.8 font ',10'
set label 14 "L (3 cells): + fail_safe, + piston_inside_slider, + spring.stiffness at upper, + lever.spring_pivot_distance at upper" at character 2, character 7.8 font ',10'
set label 15 "M (14 cells): + fail_safe, + lever.spring_attachment_arm at lower, + lever.piston_arm at lower, + lever.spring_pivot_distance at upper," at character 2, character 6.8 font ',10'
set label 16 "       + lever.slider_arm at lower" at character 2, character 5.8 font ',10'
set label 17 "N (56 cells): + fail_safe, + lever.spring_attachment_arm at lower, + lever.piston_arm at lower, + lever.spring_pivot_distance at upper" at character 2, character 4.8 font ',10'
set label 18 "O (26 cells): + fail_safe, + lever.spring_attachment_arm at lower, + lever.spring_pivot_distance at upper, + lever.slider_arm at lower" at character 2, character 3.8 font ',10'
set label 19 "P (12 cells): + fail_safe, + piston_inside_slider, + spring.preload at upper, + lever.spring_pivot_distance at upper" at character 2, character 2.8 font ',10'
set label 20 "Q (108 cells): + fail_safe, + spring.preload at upper, + lever.spring_pivot_distance at upper, + lever.slider_arm at lower" at character 2, character 1.8 font ',10'
set label 21 "grey with a cross: infeasible (38 cells)" at character 2, character 0.8 font ',10'
plot 'cells.csv' skip 1 using (strcol(37) eq 'A' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#1f77b4' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'B' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#ff7f0e' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'C' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#2ca02c' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'D' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#d62728' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'E' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#9467bd' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'F' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#8c564b' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'G' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#e377c2' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'H' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#17becf' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'I' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#bcbd22' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'J' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#aec7e8' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'K' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#ffbb78' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'L' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#98df8a' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'M' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#ff9896' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'N' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#c5b0d5' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'O' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#c49c94' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'P' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#f7b6d2' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'Q' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#9edae5' notitle, \
     'cells.csv' skip 1 using ($7 == 2 ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#c8c8c8' notitle, \
     'cells.csv' skip 1 using ($7 == 2 ? $4 : NaN):5 with points pt 2 ps 1.2 lc rgb '#505050' notitle, \
     'cells.csv' skip 1 using ($7 == 3 ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb 'black' notitle, \
     'cells.csv' skip 1 using 4:5:(strcol(37)) with labels font ',8' notitle

set output
set terminal svg size 900,1098 enhanced font 'Sans,11' background rgb 'white'
set output "active_constraints.svg"
set termoption noenhanced
set xlabel "constraint.stroke.bound_rad"
set ylabel "constraint.preload_deflection.bound_m"
set title "Least peak engaging motor torque (upward diaphragm, Fn = 3000 N)" . "\n" . "active constraints and bounds at the optimum of each cell"
unset key
unset colorbox
set bmargin 25
set label 1 "active in every feasible cell: stroke, preload_deflection" at character 2, character 20.8 font ',10'
set label 2 "A (3 cells): + spring_open_length, + piston_inside_slider, + spring.stiffness at upper, + lever.spring_attachment_arm at upper" at character 2, character 19.8 font ',10'
set label 3 "B (2 cells): + spring.stiffness at upper, + lever.spring_attachment_arm at upper, + lever.slider_arm at lower" at character 2, character 18.8 font ',10'
set label 4 "C (9 cells): + spring.stiffness at upper, + lever.spring_pivot_distance at upper, + lever.slider_arm at lower" at character 2, character 17.8 font ',10'
set label 5 "D (1 cells): + spring.stiffness at upper, + lever.piston_arm at lower, + lever.spring_pivot_distance at upper, + lever.slider_arm at lower" at character 2, character 16.8 font ',10'
set label 6 "E (4 cells): + spring.stiffness at upper, + lever.piston_arm at lower, + lever.spring_pivot_distance at upper" at character 2, character 15.8 font ',10'
set label 7 "F (1 cells): + spring_open_length, + spring.stiffness at upper, + lever.spring_attachment_arm at upper, + lever.slider_arm at lower" at character 2, character 14.8 font ',10'
set label 8 "G (2 cells): + fail_safe, + spring.stiffness at upper, + lever.spring_attachment_arm at upper, + lever.slider_arm at lower" at character 2, character 13.8 font ',10'
set label 9 "H (61 cells): + fail_safe, + spring.stiffness at upper, + lever.spring_pivot_distance at upper, + lever.slider_arm at lower" at character 2, character 12.8 font ',10'
set label 10 "I (4 cells): + fail_safe, + spring.stiffness at upper, + lever.piston_arm at lower, + lever.spring_pivot_distance at upper," at character 2, character 11.8 font ',10'
set label 11 "       + lever.slider_arm at lower" at character 2, character 10.8 font ',10'
set label 12 "J (16 cells): + fail_safe, + spring.stiffness at upper, + lever.piston_arm at lower, + lever.spring_pivot_distance at upper" at character 2, character 9.8 font ',10'
set label 13 "K (1 cells): + fail_safe, + piston_inside_slider, + spring.stiffness at upper, + lever.spring_attachment_arm at upper" at character 2, character 8.8 font ',10'
set label 14 "L (3 cells): + fail_safe, + piston_inside_slider, + spring.stiffness at upper, + lever.spring_pivot_distance at upper" at character 2, character 7.8 font ',10'
set label 15 "M (14 cells): + fail_safe, + lever.spring_attachment_arm at lower, + lever.piston_arm at lower, + lever.spring_pivot_distance at upper," at character 2, character 6.8 font ',10'
set label 16 "       + lever.slider_arm at lower" at character 2, character 5.8 font ',10'
set label 17 "N (56 cells): + fail_safe, + lever.spring_attachment_arm at lower, + lever.piston_arm at lower, + lever.spring_pivot_distance at upper" at character 2, character 4.8 font ',10'
set label 18 "O (26 cells): + fail_safe, + lever.spring_attachment_arm at lower, + lever.spring_pivot_distance at upper, + lever.slider_arm at lower" at character 2, character 3.8 font ',10'
set label 19 "P (12 cells): + fail_safe, + piston_inside_slider, + spring.preload at upper, + lever.spring_pivot_distance at upper" at character 2, character 2.8 font ',10'
set label 20 "Q (108 cells): + fail_safe, + spring.preload at upper, + lever.spring_pivot_distance at upper, + lever.slider_arm at lower" at character 2, character 1.8 font ',10'
set label 21 "grey with a cross: infeasible (38 cells)" at character 2, character 0.8 font ',10'
plot 'cells.csv' skip 1 using (strcol(37) eq 'A' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#1f77b4' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'B' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#ff7f0e' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'C' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#2ca02c' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'D' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#d62728' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'E' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#9467bd' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'F' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#8c564b' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'G' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#e377c2' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'H' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#17becf' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'I' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#bcbd22' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'J' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#aec7e8' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'K' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#ffbb78' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'L' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#98df8a' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'M' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#ff9896' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'N' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#c5b0d5' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'O' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#c49c94' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'P' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#f7b6d2' notitle, \
     'cells.csv' skip 1 using (strcol(37) eq 'Q' ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#9edae5' notitle, \
     'cells.csv' skip 1 using ($7 == 2 ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb '#c8c8c8' notitle, \
     'cells.csv' skip 1 using ($7 == 2 ? $4 : NaN):5 with points pt 2 ps 1.2 lc rgb '#505050' notitle, \
     'cells.csv' skip 1 using ($7 == 3 ? $4 : NaN):5:(dx2):(dy2) with boxxyerror lc rgb 'black' notitle, \
     'cells.csv' skip 1 using 4:5:(strcol(37)) with labels font ',8' notitle

set output

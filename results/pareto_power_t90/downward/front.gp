# Pareto front: each method's feasible, non-dominated points (front_<method>.csv); labelled markers
# (markers.csv): the paper's design, the single-objective optima ('optimum i': the optimum of objective i
# alone), the knee of the best known front.
# Rerun: gnuplot front.gp
set datafile separator ','
set key outside bottom center horizontal
set grid
set offsets graph 0.03, graph 0.25, graph 0.05, graph 0.05
set linetype 1 lc rgb '#2ca02c'
set linetype 2 lc rgb '#9467bd'
set linetype 3 lc rgb '#d62728'
set terminal pngcairo size 900,650 enhanced font 'Sans,11'
set output "front.png"
set termoption noenhanced
set title "Peak mechanical motor power vs t90, co-design on the closed loop, downward diaphragm"
set xlabel "objective 1: peak_motor_power_W"
set ylabel "objective 2: t90_s"
plot 'front_epsilon_constraint.csv' skip 1 using 3:4 with linespoints pt 7 ps 0.7 lw 1.5 lc rgb '#1f77b4' title 'epsilon-constraint (slsqp)', \
     'front_nsga2.csv' skip 1 using 3:4 with points pt 6 ps 0.9 lc rgb '#ff7f0e' title 'NSGA-II', \
     'markers.csv' skip 1 using 3:4:(stringcolumn(1) eq 'paper_design' ? 0 : (stringcolumn(1) eq 'knee' ? 2 : 1)) with points pt 5 ps 1.6 lc variable notitle, \
     'markers.csv' skip 1 using 3:4:2 with labels offset 1,1 left font ',9' notitle

set output
set terminal svg size 900,650 enhanced font 'Sans,11' background rgb 'white'
set output "front.svg"
set termoption noenhanced
set title "Peak mechanical motor power vs t90, co-design on the closed loop, downward diaphragm"
set xlabel "objective 1: peak_motor_power_W"
set ylabel "objective 2: t90_s"
plot 'front_epsilon_constraint.csv' skip 1 using 3:4 with linespoints pt 7 ps 0.7 lw 1.5 lc rgb '#1f77b4' title 'epsilon-constraint (slsqp)', \
     'front_nsga2.csv' skip 1 using 3:4 with points pt 6 ps 0.9 lc rgb '#ff7f0e' title 'NSGA-II', \
     'markers.csv' skip 1 using 3:4:(stringcolumn(1) eq 'paper_design' ? 0 : (stringcolumn(1) eq 'knee' ? 2 : 1)) with points pt 5 ps 1.6 lc variable notitle, \
     'markers.csv' skip 1 using 3:4:2 with labels offset 1,1 left font ',9' notitle

set output

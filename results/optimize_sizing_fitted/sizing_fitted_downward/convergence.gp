# Convergence of every solver: objective and largest scaled violation per model evaluation.
# Data: history_<solver>.csv. Rerun: gnuplot convergence.gp
set datafile separator ','
set datafile missing 'NaN'
set terminal pngcairo size 900,800 enhanced font 'Sans,11'
set output "convergence.png"
set multiplot layout 2,1 title "Spring and lever sizing, fitted downward diaphragm: least peak motor torque" noenhanced
set logscale x
set grid
set key top right noenhanced
set ylabel "objective [Nm]" noenhanced
set yrange [0.22819995582704564:0.55638990109182618]
plot "history_ipopt.csv" using 2:5 with steps lw 2 title "ipopt best feasible", "history_ipopt.csv" using 2:3 with points pt 7 ps 0.3 title "ipopt evaluations", \
     "history_slsqp.csv" using 2:5 with steps lw 2 title "slsqp best feasible", "history_slsqp.csv" using 2:3 with points pt 7 ps 0.3 title "slsqp evaluations"
set yrange [*:*]
set logscale y
set xlabel 'model evaluations'
set ylabel 'largest scaled violation'
plot "history_ipopt.csv" using 2:($4 > 0 ? $4 : 1e-12) with steps lw 1.5 title "ipopt", \
     "history_slsqp.csv" using 2:($4 > 0 ? $4 : 1e-12) with steps lw 1.5 title "slsqp"
unset multiplot

set output
set terminal svg size 900,800 enhanced font 'Sans,11' background rgb 'white'
set output "convergence.svg"
set multiplot layout 2,1 title "Spring and lever sizing, fitted downward diaphragm: least peak motor torque" noenhanced
set logscale x
set grid
set key top right noenhanced
set ylabel "objective [Nm]" noenhanced
set yrange [0.22819995582704564:0.55638990109182618]
plot "history_ipopt.csv" using 2:5 with steps lw 2 title "ipopt best feasible", "history_ipopt.csv" using 2:3 with points pt 7 ps 0.3 title "ipopt evaluations", \
     "history_slsqp.csv" using 2:5 with steps lw 2 title "slsqp best feasible", "history_slsqp.csv" using 2:3 with points pt 7 ps 0.3 title "slsqp evaluations"
set yrange [*:*]
set logscale y
set xlabel 'model evaluations'
set ylabel 'largest scaled violation'
plot "history_ipopt.csv" using 2:($4 > 0 ? $4 : 1e-12) with steps lw 1.5 title "ipopt", \
     "history_slsqp.csv" using 2:($4 > 0 ? $4 : 1e-12) with steps lw 1.5 title "slsqp"
unset multiplot

set output

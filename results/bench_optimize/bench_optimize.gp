# Problem 1 (studies/optimize_sizing.toml): model evaluations and CPU time per solver,
# from the paper's design and three seeded random starts. Data: bench_optimize_evaluations.csv
# (from bench_optimize, see README; the raw output is bench_optimize_output.txt). Rerun: gnuplot bench_optimize.gp
set datafile separator ','
set style data histogram
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set logscale y
set grid ytics
set xtics rotate by -30 noenhanced
set key top left
do for [format in "png svg"] {
  if (format eq "png") { set terminal pngcairo size 1000,700 enhanced font 'Sans,11' } else { set terminal svg size 1000,700 enhanced font 'Sans,11' background rgb 'white' }
  set output 'bench_optimize.'.format
  set multiplot layout 2,1 title 'Problem 1: spring and lever sizing to the same optimum'
  set ylabel 'model evaluations'
  plot 'bench_optimize_evaluations.csv' using 2:xtic(1) title 'Ipopt (exact Jet gradients)', '' using 3 title 'SLSQP (exact Jet gradients)', '' using 4 title 'COBYLA (derivative-free)'
  set ylabel 'CPU time [ms]'
  plot 'bench_optimize_evaluations.csv' using 5:xtic(1) title 'Ipopt', '' using 6 title 'SLSQP', '' using 7 title 'COBYLA'
  unset multiplot
  set output
}

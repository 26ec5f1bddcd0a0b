# Data, fit, 95 % band and residuals; data: curve.csv, points.csv. Rerun: gnuplot fit.gp
# Shaded travel ranges: the fitted force falls there (downward regions).
set datafile separator ','
set terminal pngcairo size 900,750 enhanced font 'Sans,11'
set output "fit.png"
set multiplot layout 2,1 title "Downward diaphragm, loading branch, eq. (15): polynomial degree 5 without intercept, RMSE 49.17 N" noenhanced
set size 1,0.66
set origin 0,0.32
set tmargin 3
set key bottom right noenhanced
set grid
set ylabel 'force [N]'
set format x ''
unset xlabel
set object rect from 2.2987309197101418, graph 0 to 5.3035655725836293, graph 1 fc rgb '#f4d6d6' fs solid 0.5 noborder behind
plot 'curve.csv' using 2:5:6 with filledcurves fc rgb '#9ecae1' fs solid 0.6 title '95 % confidence band', \
     'points.csv' using 5:($3==0 ? $6 : 1/0) with points pt 6 ps 0.6 lc rgb '#aaaaaa' title 'not fitted (other branch)', \
     'points.csv' using 5:($3==1 ? $6 : 1/0) with points pt 7 ps 0.5 lc rgb '#222222' title 'data (fitted)', \
     'curve.csv' using 2:3 with lines lw 2 lc rgb '#d62728' title 'fit'
set size 1,0.32
set origin 0,0
set tmargin 1
set format x '%g'
set xlabel 'travel [mm]'
set ylabel 'residual [N]'
unset key
unset object
plot 'points.csv' using 5:($3==1 ? $9 : 1/0) with impulses lc rgb '#444444', 0 lc rgb '#d62728'
unset multiplot

set output
set terminal svg size 900,750 enhanced font 'Sans,11' background rgb 'white'
set output "fit.svg"
set multiplot layout 2,1 title "Downward diaphragm, loading branch, eq. (15): polynomial degree 5 without intercept, RMSE 49.17 N" noenhanced
set size 1,0.66
set origin 0,0.32
set tmargin 3
set key bottom right noenhanced
set grid
set ylabel 'force [N]'
set format x ''
unset xlabel
set object rect from 2.2987309197101418, graph 0 to 5.3035655725836293, graph 1 fc rgb '#f4d6d6' fs solid 0.5 noborder behind
plot 'curve.csv' using 2:5:6 with filledcurves fc rgb '#9ecae1' fs solid 0.6 title '95 % confidence band', \
     'points.csv' using 5:($3==0 ? $6 : 1/0) with points pt 6 ps 0.6 lc rgb '#aaaaaa' title 'not fitted (other branch)', \
     'points.csv' using 5:($3==1 ? $6 : 1/0) with points pt 7 ps 0.5 lc rgb '#222222' title 'data (fitted)', \
     'curve.csv' using 2:3 with lines lw 2 lc rgb '#d62728' title 'fit'
set size 1,0.32
set origin 0,0
set tmargin 1
set format x '%g'
set xlabel 'travel [mm]'
set ylabel 'residual [N]'
unset key
unset object
plot 'points.csv' using 5:($3==1 ? $9 : 1/0) with impulses lc rgb '#444444', 0 lc rgb '#d62728'
unset multiplot

set output

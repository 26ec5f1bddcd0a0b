# Heat map with contours of aiding_force_N; data: surface.csv. Rerun: gnuplot surface.gp
set datafile separator ','
set view map
set pm3d map
set contour base
set cntrparam levels auto 12
set cntrlabel onecolor
unset clabel
set palette rgbformulae 33,13,10
set terminal pngcairo size 900,650 enhanced font 'Sans,11'
set output "surface.png"
set title "Fig. 13(b): F_seq over l1/l2 and l0/l2 at theta = 0.1268 rad" noenhanced
set xlabel "lever.l1_over_l2_1" noenhanced
set ylabel "lever.l0_over_l2_1" noenhanced
set cblabel "aiding_force_N" noenhanced
set xrange [0.3:1.5]
set yrange [0.1:0.9]
splot 'surface.csv' using 1:2:3 with pm3d notitle, \
      'surface.csv' using 1:2:3 with lines nosurface lc rgb 'black' notitle

set output
set terminal svg size 900,650 enhanced font 'Sans,11' background rgb 'white'
set output "surface.svg"
set title "Fig. 13(b): F_seq over l1/l2 and l0/l2 at theta = 0.1268 rad" noenhanced
set xlabel "lever.l1_over_l2_1" noenhanced
set ylabel "lever.l0_over_l2_1" noenhanced
set cblabel "aiding_force_N" noenhanced
set xrange [0.3:1.5]
set yrange [0.1:0.9]
splot 'surface.csv' using 1:2:3 with pm3d notitle, \
      'surface.csv' using 1:2:3 with lines nosurface lc rgb 'black' notitle

set output

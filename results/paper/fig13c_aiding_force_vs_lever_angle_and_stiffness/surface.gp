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
set title "Fig. 13(c): F_seq over lever angle and spring stiffness (log)" noenhanced
set xlabel "lever_angle_rad" noenhanced
set ylabel "spring.stiffness_N_m" noenhanced
set cblabel "aiding_force_N" noenhanced
set logscale y
set xrange [0:0.3]
set yrange [1000:100000000]
set cbrange [-1200:1200]
set cntrparam levels incremental -1200,200,1200
splot 'surface.csv' using 1:2:3 with pm3d notitle, \
      'surface.csv' using 1:2:3 with lines nosurface lc rgb 'black' notitle

set output
set terminal svg size 900,650 enhanced font 'Sans,11' background rgb 'white'
set output "surface.svg"
set title "Fig. 13(c): F_seq over lever angle and spring stiffness (log)" noenhanced
set xlabel "lever_angle_rad" noenhanced
set ylabel "spring.stiffness_N_m" noenhanced
set cblabel "aiding_force_N" noenhanced
set logscale y
set xrange [0:0.3]
set yrange [1000:100000000]
set cbrange [-1200:1200]
set cntrparam levels incremental -1200,200,1200
splot 'surface.csv' using 1:2:3 with pm3d notitle, \
      'surface.csv' using 1:2:3 with lines nosurface lc rgb 'black' notitle

set output

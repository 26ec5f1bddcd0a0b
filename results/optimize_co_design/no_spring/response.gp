# Closed-loop Fn and motor power, start vs optimum. Data: response.csv.
set datafile separator ','
set terminal pngcairo size 900,800 enhanced font 'Sans,11'
set output "response.png"
set multiplot layout 2,1 title 'co-design: start (dashed) vs optimum'
set grid
set key bottom right noenhanced
set ylabel 'Fn [N]'
plot 'response.csv' index 0 using 3:4 with lines lw 2 dt 2 lc 1 title "upward 3000 N, start", \
     'response.csv' index 1 using 3:4 with lines lw 2 lc 1 title "upward 3000 N, optimum", \
     'response.csv' index 2 using 3:4 with lines lw 2 dt 2 lc 2 title "downward 3000 N, start", \
     'response.csv' index 3 using 3:4 with lines lw 2 lc 2 title "downward 3000 N, optimum"
set xlabel 'time [s]'
set key top right
set ylabel "motor power Km i wm [W]"
plot 'response.csv' index 0 using 3:5 with lines lw 2 dt 2 lc 1 title "upward 3000 N, start", \
     'response.csv' index 1 using 3:5 with lines lw 2 lc 1 title "upward 3000 N, optimum", \
     'response.csv' index 2 using 3:5 with lines lw 2 dt 2 lc 2 title "downward 3000 N, start", \
     'response.csv' index 3 using 3:5 with lines lw 2 lc 2 title "downward 3000 N, optimum"
unset multiplot

set output
set terminal svg size 900,800 enhanced font 'Sans,11' background rgb 'white'
set output "response.svg"
set multiplot layout 2,1 title 'co-design: start (dashed) vs optimum'
set grid
set key bottom right noenhanced
set ylabel 'Fn [N]'
plot 'response.csv' index 0 using 3:4 with lines lw 2 dt 2 lc 1 title "upward 3000 N, start", \
     'response.csv' index 1 using 3:4 with lines lw 2 lc 1 title "upward 3000 N, optimum", \
     'response.csv' index 2 using 3:4 with lines lw 2 dt 2 lc 2 title "downward 3000 N, start", \
     'response.csv' index 3 using 3:4 with lines lw 2 lc 2 title "downward 3000 N, optimum"
set xlabel 'time [s]'
set key top right
set ylabel "motor power Km i wm [W]"
plot 'response.csv' index 0 using 3:5 with lines lw 2 dt 2 lc 1 title "upward 3000 N, start", \
     'response.csv' index 1 using 3:5 with lines lw 2 lc 1 title "upward 3000 N, optimum", \
     'response.csv' index 2 using 3:5 with lines lw 2 dt 2 lc 2 title "downward 3000 N, start", \
     'response.csv' index 3 using 3:5 with lines lw 2 lc 2 title "downward 3000 N, optimum"
unset multiplot

set output

# Closed-loop Fn responses, start vs optimum gains. Data: response.csv.
set datafile separator ','
set terminal pngcairo size 900,650 enhanced font 'Sans,11'
set output "response.png"
set grid
set key bottom right noenhanced
set xlabel 'time [s]'
set ylabel 'Fn [N]'
plot 'response.csv' index 0 using 3:4 with lines lw 2 dt 2 lc 1 title "upward 1000 N, start gains", \
     'response.csv' index 1 using 3:4 with lines lw 2 lc 1 title "upward 1000 N, optimum gains", \
     'response.csv' index 2 using 3:4 with lines lw 2 dt 2 lc 2 title "upward 3000 N, start gains", \
     'response.csv' index 3 using 3:4 with lines lw 2 lc 2 title "upward 3000 N, optimum gains", \
     'response.csv' index 4 using 3:4 with lines lw 2 dt 2 lc 3 title "downward 1000 N, start gains", \
     'response.csv' index 5 using 3:4 with lines lw 2 lc 3 title "downward 1000 N, optimum gains", \
     'response.csv' index 6 using 3:4 with lines lw 2 dt 2 lc 4 title "downward 3000 N, start gains", \
     'response.csv' index 7 using 3:4 with lines lw 2 lc 4 title "downward 3000 N, optimum gains"

set output
set terminal svg size 900,650 enhanced font 'Sans,11' background rgb 'white'
set output "response.svg"
set grid
set key bottom right noenhanced
set xlabel 'time [s]'
set ylabel 'Fn [N]'
plot 'response.csv' index 0 using 3:4 with lines lw 2 dt 2 lc 1 title "upward 1000 N, start gains", \
     'response.csv' index 1 using 3:4 with lines lw 2 lc 1 title "upward 1000 N, optimum gains", \
     'response.csv' index 2 using 3:4 with lines lw 2 dt 2 lc 2 title "upward 3000 N, start gains", \
     'response.csv' index 3 using 3:4 with lines lw 2 lc 2 title "upward 3000 N, optimum gains", \
     'response.csv' index 4 using 3:4 with lines lw 2 dt 2 lc 3 title "downward 1000 N, start gains", \
     'response.csv' index 5 using 3:4 with lines lw 2 lc 3 title "downward 1000 N, optimum gains", \
     'response.csv' index 6 using 3:4 with lines lw 2 dt 2 lc 4 title "downward 3000 N, start gains", \
     'response.csv' index 7 using 3:4 with lines lw 2 lc 4 title "downward 3000 N, optimum gains"

set output

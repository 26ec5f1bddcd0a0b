# Closed-loop responses, start vs optimum gains. Data: response.csv.
set datafile separator ','
set terminal pngcairo size 900,900 enhanced font 'Sans,11'
set output "response.png"
set grid
set key noenhanced
set xlabel 'time [s]'
set multiplot layout 2,1
set key bottom right
set ylabel 'Fn [N]'
plot 'response.csv' index 0 using 3:4 with lines lw 2 dt 2 lc 1 title "upward 1000 N, start gains", \
     'response.csv' index 1 using 3:4 with lines lw 2 lc 1 title "upward 1000 N, optimum gains", \
     'response.csv' index 2 using 3:4 with lines lw 2 dt 2 lc 2 title "upward 3000 N, start gains", \
     'response.csv' index 3 using 3:4 with lines lw 2 lc 2 title "upward 3000 N, optimum gains", \
     'response.csv' index 4 using 3:4 with lines lw 2 dt 2 lc 3 title "downward 1000 N, start gains", \
     'response.csv' index 5 using 3:4 with lines lw 2 lc 3 title "downward 1000 N, optimum gains", \
     'response.csv' index 6 using 3:4 with lines lw 2 dt 2 lc 4 title "downward 3000 N, start gains", \
     'response.csv' index 7 using 3:4 with lines lw 2 lc 4 title "downward 3000 N, optimum gains"
set key top right
set ylabel 'lp - lp* [um]'
plot 'response.csv' index 8 using 3:(($5 - 1.6) * 1000) with lines lw 2 dt 2 lc 5 title "upward 15 N push at 1.6 mm, start gains", \
     'response.csv' index 9 using 3:(($5 - 1.6) * 1000) with lines lw 2 lc 5 title "upward 15 N push at 1.6 mm, optimum gains", \
     'response.csv' index 10 using 3:(($5 - 1.6) * 1000) with lines lw 2 dt 2 lc 6 title "downward 15 N push at 1.6 mm, start gains", \
     'response.csv' index 11 using 3:(($5 - 1.6) * 1000) with lines lw 2 lc 6 title "downward 15 N push at 1.6 mm, optimum gains"
unset multiplot

set output
set terminal svg size 900,900 enhanced font 'Sans,11' background rgb 'white'
set output "response.svg"
set grid
set key noenhanced
set xlabel 'time [s]'
set multiplot layout 2,1
set key bottom right
set ylabel 'Fn [N]'
plot 'response.csv' index 0 using 3:4 with lines lw 2 dt 2 lc 1 title "upward 1000 N, start gains", \
     'response.csv' index 1 using 3:4 with lines lw 2 lc 1 title "upward 1000 N, optimum gains", \
     'response.csv' index 2 using 3:4 with lines lw 2 dt 2 lc 2 title "upward 3000 N, start gains", \
     'response.csv' index 3 using 3:4 with lines lw 2 lc 2 title "upward 3000 N, optimum gains", \
     'response.csv' index 4 using 3:4 with lines lw 2 dt 2 lc 3 title "downward 1000 N, start gains", \
     'response.csv' index 5 using 3:4 with lines lw 2 lc 3 title "downward 1000 N, optimum gains", \
     'response.csv' index 6 using 3:4 with lines lw 2 dt 2 lc 4 title "downward 3000 N, start gains", \
     'response.csv' index 7 using 3:4 with lines lw 2 lc 4 title "downward 3000 N, optimum gains"
set key top right
set ylabel 'lp - lp* [um]'
plot 'response.csv' index 8 using 3:(($5 - 1.6) * 1000) with lines lw 2 dt 2 lc 5 title "upward 15 N push at 1.6 mm, start gains", \
     'response.csv' index 9 using 3:(($5 - 1.6) * 1000) with lines lw 2 lc 5 title "upward 15 N push at 1.6 mm, optimum gains", \
     'response.csv' index 10 using 3:(($5 - 1.6) * 1000) with lines lw 2 dt 2 lc 6 title "downward 15 N push at 1.6 mm, start gains", \
     'response.csv' index 11 using 3:(($5 - 1.6) * 1000) with lines lw 2 lc 6 title "downward 15 N push at 1.6 mm, optimum gains"
unset multiplot

set output

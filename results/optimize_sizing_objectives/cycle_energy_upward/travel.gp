# Motor torque and fail-safe margin over the engagement travel. Data: travel.csv.
set datafile separator ','
set key noenhanced
set terminal pngcairo size 900,800 enhanced font 'Sans,11'
set output "travel.png"
set multiplot layout 2,1 title "start design (index 0) vs optimum (index 1)"
set grid
set key top left
set ylabel 'motor torque engaging [N m]'
plot 'travel.csv' index 0 using 2:4 with lines lw 2 title 'start', 'travel.csv' index 1 using 2:4 with lines lw 2 title 'optimum'
set xlabel 'piston travel [mm]'
set ylabel 'force [N]'
plot 'travel.csv' index 0 using 2:5 with lines lw 2 title 'Fc - Fseq, start', 'travel.csv' index 1 using 2:5 with lines lw 2 title 'Fc - Fseq, optimum', 'travel.csv' index 0 using 2:6 with lines dt 2 title 'Fseq, start', 'travel.csv' index 1 using 2:6 with lines dt 2 title 'Fseq, optimum'
unset multiplot

set output
set terminal svg size 900,800 enhanced font 'Sans,11' background rgb 'white'
set output "travel.svg"
set multiplot layout 2,1 title "start design (index 0) vs optimum (index 1)"
set grid
set key top left
set ylabel 'motor torque engaging [N m]'
plot 'travel.csv' index 0 using 2:4 with lines lw 2 title 'start', 'travel.csv' index 1 using 2:4 with lines lw 2 title 'optimum'
set xlabel 'piston travel [mm]'
set ylabel 'force [N]'
plot 'travel.csv' index 0 using 2:5 with lines lw 2 title 'Fc - Fseq, start', 'travel.csv' index 1 using 2:5 with lines lw 2 title 'Fc - Fseq, optimum', 'travel.csv' index 0 using 2:6 with lines dt 2 title 'Fseq, start', 'travel.csv' index 1 using 2:6 with lines dt 2 title 'Fseq, optimum'
unset multiplot

set output

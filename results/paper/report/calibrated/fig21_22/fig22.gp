# Fig. 22 from upshift.csv. Rerun: gnuplot fig22.gp
set datafile separator ','
set grid
set key top left
set terminal pngcairo size 1000,800 enhanced font 'Sans,11'
set output "fig22.png"
set multiplot layout 2,1 title "Oncoming motor power with and without the aiding spring (Fig. 22)" noenhanced
set title "electrical power V i of the oncoming motor" noenhanced
set ylabel "power [W]" noenhanced
unset xlabel
plot "upshift.csv" using "time_s":"motor_power_2_W" with lines lw 2 lc rgb '#1f77b4' title "with spring", \
     '' using "time_s":"motor_power_2_no_spring_W" with lines lw 2 dt 2 lc rgb '#ff7f0e' title "without spring"
set title "oncoming clamp force (same commands)" noenhanced
set ylabel "normal force [N]" noenhanced
set xlabel 'time [s]'
plot "upshift.csv" using "time_s":"normal_force_2_N" with lines lw 2 lc rgb '#1f77b4' title "with spring", \
     '' using "time_s":"normal_force_2_no_spring_N" with lines lw 2 dt 2 lc rgb '#ff7f0e' title "without spring"
unset multiplot

set output
set terminal svg size 1000,800 enhanced font 'Sans,11' background rgb 'white'
set output "fig22.svg"
set multiplot layout 2,1 title "Oncoming motor power with and without the aiding spring (Fig. 22)" noenhanced
set title "electrical power V i of the oncoming motor" noenhanced
set ylabel "power [W]" noenhanced
unset xlabel
plot "upshift.csv" using "time_s":"motor_power_2_W" with lines lw 2 lc rgb '#1f77b4' title "with spring", \
     '' using "time_s":"motor_power_2_no_spring_W" with lines lw 2 dt 2 lc rgb '#ff7f0e' title "without spring"
set title "oncoming clamp force (same commands)" noenhanced
set ylabel "normal force [N]" noenhanced
set xlabel 'time [s]'
plot "upshift.csv" using "time_s":"normal_force_2_N" with lines lw 2 lc rgb '#1f77b4' title "with spring", \
     '' using "time_s":"normal_force_2_no_spring_N" with lines lw 2 dt 2 lc rgb '#ff7f0e' title "without spring"
unset multiplot

set output

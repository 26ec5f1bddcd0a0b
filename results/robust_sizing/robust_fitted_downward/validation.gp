# Fresh-sample empirical CDFs, nominal vs robust optimum. Data: validation.csv.
set datafile separator ','
set key noenhanced
set terminal pngcairo size 1100,500 enhanced font 'Sans,11'
set output "validation.png"
set multiplot layout 1,2 title "fresh samples (20000, seed 2)"
set grid
set key bottom right
set ylabel 'empirical CDF'
set yrange [0:1]
set xlabel 'least fail-safe margin Fc - Fseq [N]'
set arrow 1 from 50,0 to 50,1 nohead dt 2 lc rgb 'red'
plot 'validation.csv' index 0 using 3:(1.0/20000) smooth cumulative lw 2 title 'nominal optimum', 'validation.csv' index 1 using 3:(1.0/20000) smooth cumulative lw 2 title 'robust optimum'
unset arrow 1
set xlabel "peak |motor_torque_engaging_Nm| [Nm]" noenhanced
plot 'validation.csv' index 0 using 4:(1.0/20000) smooth cumulative lw 2 title 'nominal optimum', 'validation.csv' index 1 using 4:(1.0/20000) smooth cumulative lw 2 title 'robust optimum'
unset multiplot

set output
set terminal svg size 1100,500 enhanced font 'Sans,11' background rgb 'white'
set output "validation.svg"
set multiplot layout 1,2 title "fresh samples (20000, seed 2)"
set grid
set key bottom right
set ylabel 'empirical CDF'
set yrange [0:1]
set xlabel 'least fail-safe margin Fc - Fseq [N]'
set arrow 1 from 50,0 to 50,1 nohead dt 2 lc rgb 'red'
plot 'validation.csv' index 0 using 3:(1.0/20000) smooth cumulative lw 2 title 'nominal optimum', 'validation.csv' index 1 using 3:(1.0/20000) smooth cumulative lw 2 title 'robust optimum'
unset arrow 1
set xlabel "peak |motor_torque_engaging_Nm| [Nm]" noenhanced
plot 'validation.csv' index 0 using 4:(1.0/20000) smooth cumulative lw 2 title 'nominal optimum', 'validation.csv' index 1 using 4:(1.0/20000) smooth cumulative lw 2 title 'robust optimum'
unset multiplot

set output

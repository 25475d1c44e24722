set terminal pngcairo size 900,600
set output "dsmc-homogeneous.png"
set logscale xy
set xlabel 'CPU seconds per replica (simulate + analyze)'
set ylabel 'relative error (spread over replicas)'
set key outside right
set title 'dsmc-homogeneous: error against work (the dashed line: slope -1/2)'
plot for [i=0:13] 'dsmc-homogeneous.dat' index i using 1:2 with linespoints title columnheader(1), 0.05*sqrt(0.466325/x) dashtype 2 lc 'black' title 'slope -1/2'

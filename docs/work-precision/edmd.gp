set terminal pngcairo size 900,600
set output "edmd.png"
set logscale xy
set xlabel 'CPU seconds per replica (simulate + analyze)'
set ylabel 'relative error (spread over replicas)'
set key outside right
set title 'edmd: error against work (the dashed line: slope -1/2)'
plot for [i=0:15] 'edmd.dat' index i using 1:2 with linespoints title columnheader(1), 0.05*sqrt(6.80213/x) dashtype 2 lc 'black' title 'slope -1/2'

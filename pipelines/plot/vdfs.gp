# figs. 5 and 6: scaled VDFs, one block per point (data: c P stderr gauss), log scale
set title title
set logscale y
set xrange [-4:4]
set yrange [1e-4:2]
set xlabel "c = v_i / v_c"
set ylabel "P(c)"
set key top right font ",9"
plot for [k=0:nb-1] data index k using 1:2:3 with yerrorlines lw 2 pt 7 ps 0.4 title columnheader(1), \
     data index 0 using 1:4 with lines lw 1 lc rgb "black" title "Gaussian"

# figs. 9-11: g(r), one block per point (data: r g stderr); ymin = ymax = 0: autoscale
set title title
set xlabel "r / sigma"
set ylabel "g(r)"
set key top right font ",8"
if (ymax > ymin) { set yrange [ymin:ymax] }
if (xmax > 0) { set xrange [0.8:xmax] } else { set xrange [2:*] }
set arrow from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb "gray"
plot for [k=0:nb-1] data index k using 1:2 with lines lw 1.5 title columnheader(1)

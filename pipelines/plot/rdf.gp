# figs. 9-11: g(r), one block per point (data: r g stderr); ymin = ymax = 0:
# autoscale; data: one file, or one per law (labels: a quoted word each),
# side by side on the same axes
nd = words(data)
if (nd > 1) { set multiplot layout 1,nd title title }
set xlabel "r / σ"
set ylabel "g(r)"
set key top right font ",8"
if (ymax > ymin) { set yrange [ymin:ymax] } else {
  top = 0
  do for [d=1:nd] { stats word(data, d) using 2 nooutput; if (STATS_max > top) { top = STATS_max } }
  set yrange [0:1.05 * top]
}
if (xmax > 0) { set xrange [0.8:xmax] } else { set xrange [2:*] }
set arrow from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb "gray"
do for [d=1:nd] {
  f = word(data, d)
  if (nd > 1) { set title word(labels, d) } else { set title title." (".word(labels, 1).")" }
  plot for [k=0:nb-1] f index k using 1:2 with lines lw 1.5 title columnheader(1)
}
if (nd > 1) { unset multiplot }

# figs. 7 and 8: -ln(-ln(P/P0)) against ln c, one block per phi, shifted
# apart; data: one file, or one per law (labels: a quoted word each), side
# by side on the same axes
nd = words(data)
if (nd > 1) { set multiplot layout 1,nd title title }
set xlabel "ln c"
set ylabel "-ln(-ln(P(c)/P(0))) + shift"
set xrange [-2.5:1.8]
set yrange [-6:6]
set key bottom right font ",9"
do for [d=1:nd] {
  f = word(data, d)
  if (nd > 1) { set title word(labels, d) } else { set title title." (".word(labels, 1).")" }
  plot for [k=0:nb-1] f index k using 1:($2 + 0.5 * k):3 with yerrorbars pt 7 ps 0.5 title columnheader(1), \
       for [k=0:nb-1] f index k using 1:($4 + 0.5 * k) with lines lc rgb "black" notitle
}
if (nd > 1) { unset multiplot }

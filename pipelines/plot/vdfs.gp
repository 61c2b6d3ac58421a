# figs. 5 and 6: scaled VDFs, one block per point (data: c P stderr gauss),
# log scale; data: one file, or one per law (labels: a quoted word each),
# side by side on the same axes
nd = words(data)
if (nd > 1) { set multiplot layout 1,nd title title }
set logscale y
set xrange [-4:4]
set yrange [1e-4:2]
set xlabel "c = v_i / v_c"
set ylabel "P(c)"
set key top right font ",9"
do for [d=1:nd] {
  f = word(data, d)
  if (nd > 1) { set title word(labels, d) } else { set title title." (".word(labels, 1).")" }
  plot for [k=0:nb-1] f index k using 1:2:3 with yerrorlines lw 2 pt 7 ps 0.4 title columnheader(1), \
       f index 0 using 1:4 with lines lw 1 lc rgb "black" title "Gaussian"
}
if (nd > 1) { unset multiplot }

# fig. E1: the paper's checks of the Einstein law: MSD/(4t) against t, and
# the local slope of log MSD against log t (1 where MSD = 4 D t), one block
# per point (data: t MSD/4t stderr slope); the shaded band is the D fit's
# window.  data: one file, or one per law (labels: a quoted word each)
nd = words(data)
set multiplot layout 2,nd title "fig. E1: the Einstein law: MSD/(4t) and d ln MSD / d ln t, 40 s and 80 s runs, L 16 and 22.63 cm"
set logscale x
set xrange [0.01:*]
set xlabel "t (s)"
set key bottom right font ",8"
set object 1 rectangle from first fit_from, graph 0 to first fit_to, graph 1 behind fillcolor rgb "#eeeeee" fillstyle solid noborder
do for [d=1:nd] {
  f = word(data, d)
  set title "MSD/(4t), ".word(labels, d)
  set ylabel "MSD/(4t) (cm^2/s)"
  set yrange [0:*]
  plot for [k=0:nb-1] f index k using 1:2:3 with yerrorlines pt 7 ps 0.3 title columnheader(1)
}
do for [d=1:nd] {
  f = word(data, d)
  set title "local slope, ".word(labels, d)
  set ylabel "d ln MSD / d ln t"
  set yrange [0.5:2.1]
  set arrow 1 from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb "gray"
  plot for [k=0:nb-1] f index k using 1:4 with lines lw 1.5 title columnheader(1)
  unset arrow 1
}
unset multiplot

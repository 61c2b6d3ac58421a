# fig. E2: the velocity autocorrelation C(t)/C(0), |C| on log-log axes with a
# t^-1 line for the eye (a 2D long-time tail), and the Green-Kubo D(t), half
# the integral of C, which levels off at D where the Einstein law holds; one
# block per point (data: t C/C0 stderr D_GK).  data: one file, or one per law
nd = words(data)
set multiplot layout 2,nd title "fig. E2: velocity autocorrelation and Green-Kubo D"
set logscale xy
set xrange [0.01:*]
set yrange [1e-4:1.5]
set xlabel "t (s)"
set key bottom left font ",8"
do for [d=1:nd] {
  f = word(data, d)
  set title "|C(t)| / C(0), ".word(labels, d)
  set ylabel "|C(t)| / C(0)"
  plot for [k=0:nb-1] f index k using 1:(abs($2)) with lines lw 1.5 title columnheader(1), \
       0.01 / x with lines dt 2 lc rgb "black" title "∝ 1/t"
}
unset logscale y
set yrange [0:*]
set key bottom right
do for [d=1:nd] {
  f = word(data, d)
  set title "Green-Kubo D(t), ".word(labels, d)
  set ylabel "D(t) (cm^2/s)"
  plot for [k=0:nb-1] f index k using 1:4 with lines lw 1.5 title columnheader(1)
}
unset multiplot

# fig. 2: one grain's trajectory for e_n = 1 and 0.36 (data: two blocks of x y)
# data: one file, or one per law (labels: a quoted word each), side by side
nd = words(data)
if (nd > 1) { set multiplot layout 1,nd title sprintf("fig. 2: one grain's trajectory, φ %s, Γ %s", phi, G) }
set size ratio -1
set xlabel "x (cm, unwrapped)"
set ylabel "y (cm, unwrapped)"
set key top left
do for [d=1:nd] {
  f = word(data, d)
  if (nd > 1) { set title word(labels, d) } else { set title sprintf("fig. 2: one grain's trajectory, φ %s, Γ %s (%s)", phi, G, word(labels, 1)) }
  plot f index 0 using 1:2 with lines lw 1 lc rgb "blue" title "e_n = 1", \
       f index 1 using 1:2 with lines lw 1 lc rgb "forest-green" title "e_n = 0.36"
}
if (nd > 1) { unset multiplot }

# fig. 4: T_g against phi (data: Gamma e_n phi N T_g T_g-stderr), a panel per
# Gamma; with one file per law (labels: a quoted word each), a row per law,
# all on the same axes
nd = words(data)
set multiplot layout nd,2 title "fig. 4: granular temperature against packing fraction"
top = 0
do for [d=1:nd] { stats word(data, d) using ($5 + $6) nooutput; if (STATS_max > top) { top = STATS_max } }
set yrange [0:1.1 * top]
lo = 1; hi = 0
do for [d=1:nd] { stats word(data, d) using 3 nooutput; if (STATS_min < lo) { lo = STATS_min }; if (STATS_max > hi) { hi = STATS_max } }
set xrange [lo - 0.02:hi + 0.02]
set xtics 0.05 format "%.2f"
set xlabel "φ"
set ylabel "T_g (cm^2/s^2)"
set key top right
do for [d=1:nd] {
  do for [g in G1." ".G2] {
    set title "Γ ".g.(words(labels) > 0 ? ", ".word(labels, d) : "")
    plot for [e in "1.0 0.66 0.36"] word(data, d) using ($3):(strcol(1) eq g && strcol(2) eq e ? $5 : 1/0):($6) \
         with yerrorlines pt 7 title "e_n ".e
  }
}
unset multiplot

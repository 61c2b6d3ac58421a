# fig. 4: T_g against phi (data: Gamma e_n phi N T_g T_g-stderr)
set multiplot layout 1,2 title "fig. 4: granular temperature against packing fraction"
set xlabel "phi"
set ylabel "T_g (cm^2/s^2)"
set key top right
do for [g in G1." ".G2] {
  set title "Gamma ".g
  plot for [e in "1.0 0.66 0.36"] data using ($3):(strcol(1) eq g && strcol(2) eq e ? $5 : 1/0):($6) \
       with yerrorlines pt 7 title "e_n ".e
}
unset multiplot

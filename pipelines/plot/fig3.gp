# fig. 3: D against phi (data: Gamma e_n phi N D D-stderr slope)
set multiplot layout 1,2 title "fig. 3: diffusion coefficient against packing fraction"
set xlabel "phi"
set ylabel "D (cm^2/s)"
set key top right
do for [g in G1." ".G2] {
  set title "Gamma ".g
  plot for [e in "0.36 0.66 1.0"] data using ($3):(strcol(1) eq g && strcol(2) eq e ? $5 : 1/0):($6) \
       with yerrorlines pt 7 title "e_n ".e
}
unset multiplot

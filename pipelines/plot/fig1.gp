# fig. 1: the gas from above, scatterers white, grains yellow (data: x y radius kind)
set title sprintf("fig. 1: snapshot from above (Γ 3.5, e_n 0.36, φ %s)", phi)
set size ratio -1
set xrange [0:L]
set yrange [0:L]
set xlabel "x (cm)"
set ylabel "y (cm)"
set object 1 rectangle from graph 0,0 to graph 1,1 behind fillcolor rgb "#404040" fillstyle solid
set style fill solid 1.0 border rgb "black"
plot data using 1:2:3:($4 == 0 ? 0xffffff : 0xffd700) with circles lc rgb variable notitle

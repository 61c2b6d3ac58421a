# fig. 2: one grain's trajectory for e_n = 1 and 0.36 (data: two blocks of x y)
set title "fig. 2: one grain's trajectory, phi 0.15, Gamma 3.5"
set size ratio -1
set xlabel "x (cm, unwrapped)"
set ylabel "y (cm, unwrapped)"
set key top left
plot data index 0 using 1:2 with lines lw 1 lc rgb "blue" title "e_n = 1", \
     data index 1 using 1:2 with lines lw 1 lc rgb "forest-green" title "e_n = 0.36"

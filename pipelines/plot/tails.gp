# figs. 7 and 8: -ln(-ln(P/P0)) against ln c, one block per phi, shifted apart
set title title
set xlabel "ln c"
set ylabel "-ln(-ln(P(c)/P(0))) + shift"
set key bottom left font ",9"
plot for [k=0:nb-1] data index k using 1:($2 + 0.5 * k):3 with yerrorbars pt 7 ps 0.5 title columnheader(1), \
     for [k=0:nb-1] data index k using 1:($4 + 0.5 * k) with lines lc rgb "black" notitle

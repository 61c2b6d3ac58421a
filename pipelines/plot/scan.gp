# scan.gp -- the rolling-resistance scan (data: scan.sh's table, a block per
# point): P(0)/P_G(0), T_g, D and the VDF's tail slopes against mu_r, one
# line per point; mu_r = 0 is drawn at x0 (a log axis has no 0) and
# labelled 0.  Settings: data, labels (the points' legends, quoted words),
# x0, title.
set multiplot layout 2,2 title title
set logscale x
stats data using 1 nooutput
set xrange [x0 / 1.6:STATS_max * 1.6]
set xlabel "rolling resistance μ_r"
xv(m) = (m == 0 ? x0 : m)
set xtics add ("0" x0)
np = words(labels)
set ylabel "P(0) / P_G(0)"
set key top left Left reverse font ",9" samplen 2
plot for [k=1:np] data index (k - 1) using (xv($1)):3:4 with yerrorlines pt 7 lc k title word(labels, k), \
     1 with lines dt 2 lc "black" notitle, 1.2 with lines dt 3 lc "grey" title "1.2: the report's strong peak"
set key off
set ylabel "T_g (cm^2/s^2)"
plot for [k=1:np] data index (k - 1) using (xv($1)):5:6 with yerrorlines pt 7 lc k
set ylabel "D (cm^2/s)"
plot for [k=1:np] data index (k - 1) using (xv($1)):7:8 with yerrorlines pt 7 lc k
set ylabel "VDF tail slope: mid (filled), outer (open)"
plot for [k=1:np] data index (k - 1) using (xv($1)):9:10 with yerrorlines pt 7 lc k, \
     for [k=1:np] data index (k - 1) using (xv($1)):11:12 with yerrorlines pt 6 dt 2 lc k
unset multiplot

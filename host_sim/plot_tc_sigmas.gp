# plot_tc_sigmas.gp - sigmas of the temperature coefficients over time, from
# a host_sim trace (--trace FILE.csv), in engineering units, one panel per
# group, for one unit.
#   gnuplot -e "trace='trace.csv'; out='tc_sigmas.png'; unit=1" host_sim/plot_tc_sigmas.gp
if (!exists("trace")) trace = "trace.csv"
if (!exists("out")) out = "tc_sigmas.png"
if (!exists("unit")) unit = 1

set terminal pngcairo size 1200,1500 font ",10"
set output out
set datafile separator ","
set key top right
set logscale y
set grid
set xlabel "time since the first sample (min)"

# SI -> engineering units (sc_params.h): ug, ppm, deg/h
ug = 9.80665e-6
ppm = 1e-6
degh = 4.84813681109536e-6

t(u) = column("unit_id") == u ? column("t_s") / 60.0 : NaN
s(name, k) = column(name . ".sigma") / k

set multiplot layout 5,1 title sprintf("selfcal: 1-sigma of the temperature coefficients, unit %d (%s)", unit, trace)
set ylabel "ug/C"
set title "acc.bias_tc" noenhanced
plot for [a in "x y z"] trace using (t(unit)):(s("acc.bias_tc." . a, ug)) with lines lw 2 title a
set ylabel "ppm/C"
set title "acc.scale_tc" noenhanced
plot for [a in "x y z"] trace using (t(unit)):(s("acc.scale_tc." . a, ppm)) with lines lw 2 title a
set ylabel "deg/h/C"
set title "gyro.bias_tc" noenhanced
plot for [a in "x y z"] trace using (t(unit)):(s("gyro.bias_tc." . a, degh)) with lines lw 2 title a
set ylabel "ppm/C"
set title "gyro.scale_tc" noenhanced
plot for [a in "x y z"] trace using (t(unit)):(s("gyro.scale_tc." . a, ppm)) with lines lw 2 title a
set ylabel "deg/h/(C/s)"
set title "gyro.bias_tdot" noenhanced
plot for [a in "x y z"] trace using (t(unit)):(s("gyro.bias_tdot." . a, degh)) with lines lw 2 title a
unset multiplot

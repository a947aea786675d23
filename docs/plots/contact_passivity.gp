# The contact (docs/model.md): Im of Ledsgård's rail point receptance on the
# thesis's centre-line contact and on the strip mean. A passive track at rest
# has Im α ≤ 0 at every f > 0 (the force does work on it); above zero the
# track returns energy to the force.
load 'docs/plots/style.gp'
set output img.'/contact_passivity.png'
set title 'Ledsgård (tables 8.1, 8.2), rail point receptance at rest: Im α > 0 is an active track' font ',13'
set xrange [40:100]
set xlabel 'frequency f (Hz)'
set ylabel 'Im α (10^{-9} m/N)'
set key left bottom
set object 1 rect from graph 0, first 0 to graph 1, graph 1 fc rgb '#fbe3e1' fs solid 0.6 noborder behind
set label 1 'active: energy flows back to the force' at 42, graph 0.93 font ',11' tc rgb c2
s = 1e9
plot data.'/receptance_ledsgard_centre_line.dat' u 1:($5*s) w lp pt 7 ps 0.5 lc rgb c2 lw 2 t 'centre line (thesis eq 5.35)', \
     data.'/receptance_ledsgard_strip_mean.dat' u 1:($5*s) w lp pt 5 ps 0.5 lc rgb c1 lw 2 t 'strip mean', \
     0 w l lc rgb 'black' lw 1 notitle

# The three contacts side by side (docs/model.md, "The rigid strip" and "Which
# contact"; docs/validation.md §7): Ledsgård (tables 8.1, 8.2). Left and
# middle: |rail| and |ground under the track| receptance at rest, from
# make_plots.sh's receptance_ledsgard_<contact> jobs (data); right: the X2000
# stand-in at 200 km/h, total vertical velocity level at 7.5 m, from
# passby_plots.sh's ledsgard_x2000_200kmh[_<contact>] jobs (pdata).
load 'docs/plots/style.gp'
if (!exists("pdata")) pdata = 'build/plots/passby/data'
set terminal pngcairo size 1650,560 enhanced font 'DejaVu Sans,12' linewidth 1.5
set output img.'/contacts.png'
set multiplot layout 1,3 title 'Ledsgård: the three contacts — centre line (thesis eq 5.35), strip mean (default), rigid strip' font ',13'
set key right top font ',11'
set logscale y
set format y '10^{%L}'
set xrange [1:100]
set xlabel 'frequency f (Hz)'
set title 'rail point receptance at rest'
set ylabel '|α| (m/N)'
plot data.'/receptance_ledsgard_centre_line.dat' u 1:3 w l lc rgb c2 lw 2 t 'centre line', \
     data.'/receptance_ledsgard_strip_mean.dat' u 1:3 w l lc rgb c1 lw 2 t 'strip mean', \
     data.'/receptance_ledsgard_rigid.dat' u 1:3 w l lc rgb c3 lw 2 t 'rigid strip'
set title 'ground under the track (y = 0) per unit rail force'
set ylabel '|w_{ground}/F| (m/N)'
plot data.'/receptance_ledsgard_centre_line.dat' u 1:2 w l lc rgb c2 lw 2 t 'centre line', \
     data.'/receptance_ledsgard_strip_mean.dat' u 1:2 w l lc rgb c1 lw 2 t 'strip mean', \
     data.'/receptance_ledsgard_rigid.dat' u 1:2 w l lc rgb c3 lw 2 t 'rigid strip'
unset logscale y
set format y '%g'
set logscale x
set xrange [0.9:110]
set xtics ('1' 1, '2' 2, '4' 4, '8' 8, '16' 16, '31.5' 31.5, '63' 63, '100' 100)
set xlabel 'one-third octave band centre (Hz)'
set ylabel 'L_v (dB re 10^{-9} m/s)'
set yrange [40:180]
set title 'X2000, 200 km/h, 7.5 m: total (solid), quasi-static (dashed)' font ',11'
set key left bottom font ',10'
plot pdata.'/ledsgard_x2000_200kmh_centre_line_y7.5.dat' u 1:4 w lp pt 7 ps 0.5 lc rgb c2 t 'centre line (warns: active)', \
     pdata.'/ledsgard_x2000_200kmh_y7.5.dat' u 1:4 w lp pt 5 ps 0.5 lc rgb c1 t 'strip mean', \
     pdata.'/ledsgard_x2000_200kmh_rigid_y7.5.dat' u 1:4 w lp pt 9 ps 0.6 lc rgb c3 t 'rigid strip', \
     pdata.'/ledsgard_x2000_200kmh_centre_line_y7.5.dat' u 1:2 w l dt 2 lc rgb c2 notitle, \
     pdata.'/ledsgard_x2000_200kmh_y7.5.dat' u 1:2 w l dt 2 lc rgb c1 notitle, \
     pdata.'/ledsgard_x2000_200kmh_rigid_y7.5.dat' u 1:2 w l dt 2 lc rgb c3 notitle
unset multiplot

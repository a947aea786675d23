# Pass-by figures of docs/validation.md §7 (thesis §7.7.2 and ch. 8), from
# docs/plots/passby_plots.sh: one-third octave vertical velocity levels.
load 'docs/plots/style.gp'
set logscale x
set xrange [0.9:110]
set xtics ('1' 1, '2' 2, '4' 4, '8' 8, '16' 16, '31.5' 31.5, '63' 63, '100' 100)
set xlabel 'one-third octave band centre (Hz)'
set ylabel 'L_v (dB re 10^{-9} m/s)'
set key left top font ',11'

set terminal pngcairo size 1500,520 enhanced font 'DejaVu Sans,12' linewidth 1.5
set output img.'/passby_mk3_tracks.png'
set multiplot layout 1,3 title 'Mk3 coach on the softer ground, receiver 10 m: total (solid) and quasi-static (dashed)' font ',13'
do for [c in "25 60 83"] {
    set title sprintf('%s m/s', c)
    set yrange [0:130]
    plot data.'/mk3_lighter_softer_'.c.'_y10.dat' u 1:4 w lp pt 7 ps 0.6 lc rgb c1 t 'lighter', \
         data.'/mk3_heavier_softer_'.c.'_y10.dat' u 1:4 w lp pt 5 ps 0.6 lc rgb c2 t 'heavier', \
         data.'/mk3_slab_softer_'.c.'_y10.dat' u 1:4 w lp pt 9 ps 0.7 lc rgb c3 t 'slab', \
         data.'/mk3_lighter_softer_'.c.'_y10.dat' u 1:2 w l dt 2 lc rgb c1 notitle, \
         data.'/mk3_heavier_softer_'.c.'_y10.dat' u 1:2 w l dt 2 lc rgb c2 notitle, \
         data.'/mk3_slab_softer_'.c.'_y10.dat' u 1:2 w l dt 2 lc rgb c3 notitle
}
unset multiplot

set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,13' linewidth 1.5
set output img.'/passby_mk3_distance.png'
set title 'Mk3 coach, lighter track, softer ground, 25 m/s: total (solid), quasi-static (dashed)'
set yrange [0:120]
plot data.'/mk3_lighter_softer_25_y5.dat' u 1:4 w lp pt 7 ps 0.6 lc rgb c1 t '5 m', \
     data.'/mk3_lighter_softer_25_y10.dat' u 1:4 w lp pt 5 ps 0.6 lc rgb c2 t '10 m', \
     data.'/mk3_lighter_softer_25_y20.dat' u 1:4 w lp pt 9 ps 0.7 lc rgb c3 t '20 m', \
     data.'/mk3_lighter_softer_25_y5.dat' u 1:2 w l dt 2 lc rgb c1 notitle, \
     data.'/mk3_lighter_softer_25_y10.dat' u 1:2 w l dt 2 lc rgb c2 notitle, \
     data.'/mk3_lighter_softer_25_y20.dat' u 1:2 w l dt 2 lc rgb c3 notitle

set terminal pngcairo size 1500,560 enhanced font 'DejaVu Sans,12' linewidth 1.5
set output img.'/passby_ledsgard.png'
set multiplot layout 1,2 title 'Ledsgård, X2000 stand-in, 7.5 m: quasi-static (dashed), dynamic (dotted), total (solid)' font ',13'
set yrange [40:180]
do for [m in "centre_line strip_mean"] {
    sfx = m eq 'centre_line' ? '_centre_line' : ''
    set title m eq 'strip_mean' ? 'strip-mean contact (passive)' : 'centre-line contact (thesis eq 5.35)'
    if (m eq 'centre_line') {
        set label 1 '200 km/h warns: rms wheel-rail force 323 x static;' at 5.5,53 font ',10'
        set label 2 'the track at rest is active at 72-79 Hz' at 5.5,46 font ',10'
    } else {
        unset label 1
        unset label 2
    }
    plot data.'/ledsgard_x2000_70kmh'.sfx.'_y7.5.dat' u 1:4 w lp pt 7 ps 0.6 lc rgb c1 t '70 km/h total', \
         data.'/ledsgard_x2000_70kmh'.sfx.'_y7.5.dat' u 1:2 w l dt 2 lc rgb c1 t '70 km/h quasi-static', \
         data.'/ledsgard_x2000_70kmh'.sfx.'_y7.5.dat' u 1:3 w l dt 3 lc rgb c1 t '70 km/h dynamic', \
         data.'/ledsgard_x2000_200kmh'.sfx.'_y7.5.dat' u 1:4 w lp pt 5 ps 0.6 lc rgb c2 t '200 km/h total', \
         data.'/ledsgard_x2000_200kmh'.sfx.'_y7.5.dat' u 1:2 w l dt 2 lc rgb c2 t '200 km/h quasi-static', \
         data.'/ledsgard_x2000_200kmh'.sfx.'_y7.5.dat' u 1:3 w l dt 3 lc rgb c2 t '200 km/h dynamic'
}
unset multiplot
unset label 1
unset label 2

set terminal pngcairo size 1400,560 enhanced font 'DejaVu Sans,12' linewidth 1.5
set output img.'/passby_sites.png'
set multiplot layout 1,2 title 'Thesis ch. 8 sites: total (solid), quasi-static (dashed), dynamic (dotted)' font ',13'
set title 'Via Tedalda, five Mk3 coaches (ETR500 stand-in), 25 m/s'
set yrange [0:110]
plot data.'/via_tedalda_etr500_25_y13.dat' u 1:4 w lp pt 7 ps 0.6 lc rgb c1 t '13 m', \
     data.'/via_tedalda_etr500_25_y26.2.dat' u 1:4 w lp pt 5 ps 0.6 lc rgb c2 t '26.2 m', \
     data.'/via_tedalda_etr500_25_y13.dat' u 1:2 w l dt 2 lc rgb c1 notitle, \
     data.'/via_tedalda_etr500_25_y26.2.dat' u 1:2 w l dt 2 lc rgb c2 notitle
set title 'Burton Joyce, five loaded HAA wagons, 14 m/s, 10 m'
plot data.'/burton_joyce_haa_14_y10.dat' u 1:4 w lp pt 7 ps 0.6 lc rgb c1 t 'total', \
     data.'/burton_joyce_haa_14_y10.dat' u 1:2 w l dt 2 lc rgb c1 t 'quasi-static', \
     data.'/burton_joyce_haa_14_y10.dat' u 1:3 w l dt 3 lc rgb c2 t 'dynamic'
unset multiplot

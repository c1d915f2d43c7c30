# The charts of scripts/bench accuracy, from the CSV files bench_accuracy wrote:
#   gnuplot -e "dir='docs/charts'" bench/accuracy/charts.gp
set datafile separator ','
set terminal pngcairo size 900,560 font 'DejaVu Sans,11' noenhanced
set grid
set key top right box opaque
set style data linespoints
set pointsize 1.2
keep(col, name) = (strcol(1) eq name) ? column(col) : 1/0

# 1. Anti-aliasing: RMSE and max error against render time, uniform against adaptive.
# One key for both panels, beside them: inside either it hid points.
set output dir.'/aa.png'
set terminal pngcairo size 1200,560 font 'DejaVu Sans,11' noenhanced
set multiplot layout 1,2 margins 0.08,0.74,0.11,0.88 spacing 0.09 title 'Anti-aliasing (bench/scenes/aa.mi): error against a 1024-sample reference'
set logscale xy
set xlabel 'render time (s)'
set ylabel 'RMSE'
set key at screen 0.995,0.88 right top box opaque
set xrange [0.003:1]
set yrange [0.004:0.3]
plot dir.'/aa.csv' using 5:(keep(6, 'uniform')) title 'uniform 1/4/16/64 spp' lw 2, \
     '' using 5:(keep(6, 'adaptive -1..3')) title 'adaptive -1 3', \
     '' using 5:(keep(6, 'adaptive 0..3')) title 'adaptive 0 3', \
     '' using 5:(keep(6, 'adaptive 1..3')) title 'adaptive 1 3', \
     '' using 5:(keep(6, 'adaptive 0..2')) title 'adaptive 0 2', \
     '' using 5:(keep(6, 'adaptive 1..2')) title 'adaptive 1 2', \
     '' using 5:(keep(6, 'adaptive 1..3 growth 4')) title 'adaptive 1 3, growth 4' lw 2, \
     '' using 5:(keep(6, 'adaptive 0..3 growth 4')) title 'adaptive 0 3, growth 4' lw 2, \
     '' using 5:(keep(6, 'uniform jitter')) title 'uniform, jitter 1' lw 2 dt 2, \
     '' using 5:(keep(6, 'adaptive 1..3 jitter')) title 'adaptive 1 3, jitter 1' dt 2, \
     '' using 5:(keep(6, 'adaptive 1..2 jitter')) title 'adaptive 1 2, jitter 1' dt 2, \
     '' using 5:(keep(6, 'oracle 0..3')) title 'bound, from 1 spp' with points pt 7 ps 1.8, \
     '' using 5:(keep(6, 'oracle 1..3')) title 'bound, from 4 spp' with points pt 5 ps 1.8
set ylabel 'largest error of one pixel'
unset key
set autoscale y
plot dir.'/aa.csv' using 5:(keep(7, 'uniform')) title 'uniform 1/4/16/64 spp' lw 2, \
     '' using 5:(keep(7, 'adaptive -1..3')) title 'adaptive -1 3', \
     '' using 5:(keep(7, 'adaptive 0..3')) title 'adaptive 0 3', \
     '' using 5:(keep(7, 'adaptive 1..3')) title 'adaptive 1 3', \
     '' using 5:(keep(7, 'adaptive 0..2')) title 'adaptive 0 2', \
     '' using 5:(keep(7, 'adaptive 1..2')) title 'adaptive 1 2', \
     '' using 5:(keep(7, 'adaptive 1..3 growth 4')) title 'adaptive 1 3, growth 4' lw 2, \
     '' using 5:(keep(7, 'adaptive 0..3 growth 4')) title 'adaptive 0 3, growth 4' lw 2, \
     '' using 5:(keep(7, 'uniform jitter')) title 'uniform, jitter 1' lw 2 dt 2, \
     '' using 5:(keep(7, 'adaptive 1..3 jitter')) title 'adaptive 1 3, jitter 1' dt 2, \
     '' using 5:(keep(7, 'adaptive 1..2 jitter')) title 'adaptive 1 2, jitter 1' dt 2
unset multiplot
set terminal pngcairo size 900,560 font 'DejaVu Sans,11' noenhanced
set key default
set key top right box opaque
set autoscale xy

# 1b. The same scene at 1920 x 1440: RMSE against render time near uniform 16's.
set output dir.'/aa_large.png'
set title 'Anti-aliasing at 1920 x 1440 (bench/scenes/aa.mi): RMSE against a 1024-sample reference'
set xlabel 'render time (s)'
set ylabel 'RMSE'
set logscale xy
set key top right box opaque
plot dir.'/aa_large.csv' using 5:(keep(6, 'uniform')) title 'uniform 1/4/16/64 spp' lw 2, \
     '' using 5:(keep(6, 'adaptive 0..3')) title 'adaptive 0 3', \
     '' using 5:(keep(6, 'adaptive 1..3')) title 'adaptive 1 3', \
     '' using 5:(keep(6, 'adaptive 1..2')) title 'adaptive 1 2', \
     '' using 5:(keep(6, 'adaptive 0..3 growth 4')) title 'adaptive 0 3, contrast growth 4' lw 2, \
     '' using 5:(keep(6, 'oracle 0..3')) title 'bound, from 1 spp' with points pt 7 ps 1.8, \
     '' using 5:(keep(6, 'oracle 1..3')) title 'bound, from 4 spp' with points pt 5 ps 1.8
unset title
unset logscale
set autoscale xy

# 2. Area-light noise against Lambert's closed form, with the 1/sqrt(N) line.
set output dir.'/area_light.png'
set title "Area-light noise (bench/scenes/area_light.mi): RMSE against Lambert's polygon irradiance"
set xlabel 'render time (s)'
set ylabel 'RMSE (irradiance units)'
set key top right
plot dir.'/area_light.csv' using 2:3 title 'sandray, light samples N = 1..1024' lw 2, \
     '' using 2:3:(sprintf('%d', $1)) with labels offset 1.2,0.8 notitle, \
     '' using 2:5 title 'RMSE(1) / sqrt(N)' dt 2 lw 2
unset title

# 3. Pixel filters: error against the pixel-area reference, against time, 1..64 samples.
set output dir.'/filters.png'
set title 'Pixel filters (bench/scenes/edge.mi), 1/4/16/64 samples per pixel'
set ylabel 'RMSE against the pixel-area average'
plot for [f in 'box triangle gauss mitchell lanczos'] dir.'/filters.csv' using 3:(keep(4, f)) title f
unset title

# 4. Trace depth: error against depth 16.
set output dir.'/trace_depth.png'
set title 'Trace depth (bench/scenes/trace_depth.mi): error against depth 16'
set ylabel 'RMSE'
plot dir.'/trace_depth.csv' using 2:3 title 'depth 1..8' lw 2, '' using 2:3:(sprintf('%d', $1)) with labels offset 1,0.8 notitle
unset title

# 5. Sandbox cost: the sandboxed over the in-process time as the image, the scene and the job grow.
set output dir.'/sandbox.png'
set terminal pngcairo size 1200,420 font 'DejaVu Sans,10' noenhanced
set multiplot layout 1,3 title 'Sandbox cost: -sandbox all over in-process (ratio; 1 = free)'
unset logscale y
set logscale x
set key top right
set ylabel 'sandboxed / in-process'
set xlabel 'pixels in the image, 100,352 triangles'
plot dir.'/sandbox.csv' using 2:(keep(6, 'resolution')) title 'total wall time' lw 2, \
     '' using 2:(keep(9, 'resolution')) title 'render phase' lw 2
set xlabel 'triangles, 640 x 360'
plot dir.'/sandbox.csv' using 3:(keep(6, 'triangles')) title 'total wall time' lw 2, \
     '' using 3:(keep(9, 'triangles')) title 'render phase' lw 2
set xlabel 'rows of a band (-task_size n: n x n pixels), 1280 x 720'
set xrange [0.7:200]
set key top left  # the tallest bands cost most: their points are top right
plot dir.'/sandbox.csv' using 10:(keep(6, 'band rows')) title 'total wall time' lw 2, \
     '' using 10:(keep(9, 'band rows')) title 'render phase' lw 2
unset multiplot
set xrange [*:*]
set key top right

# 6. Scaling: time against triangles, instances and what the scene does not use.
set output dir.'/scaling.png'
set terminal pngcairo size 1200,420 font 'DejaVu Sans,10' noenhanced
set format x '1e%T'
set multiplot layout 1,3 title 'Scaling: reading, preparing (BVH builds included) and rendering (320 x 180; the last panel 640 x 360)'
set logscale xy
set key top left
set ylabel 'seconds'
set xlabel 'triangles'
set xrange [500:2e7]
plot dir.'/scaling.csv' using 2:(keep(4, 'triangles')) title 'read', '' using 2:(keep(5, 'triangles')) title 'prepare', \
     '' using 2:(keep(6, 'triangles')) title 'render'
set xlabel 'instances of one 200-triangle object'
set xrange [0.5:2e5]
plot dir.'/scaling.csv' using 2:(keep(4, 'instances')) title 'read', '' using 2:(keep(5, 'instances')) title 'prepare', \
     '' using 2:(keep(6, 'instances')) title 'render'
set xlabel 'unused declarations, materials, objects (+1)'
set xrange [0.5:2e4]
plot dir.'/scaling.csv' using ($2 + 1):(keep(4, 'unused declarations (640 x 360)')) title 'read', \
     '' using ($2 + 1):(keep(5, 'unused declarations (640 x 360)')) title 'prepare', \
     '' using ($2 + 1):(keep(6, 'unused declarations (640 x 360)')) title 'render'
unset multiplot
set format x
set autoscale x

# Stability: acne far from the origin, and the thin line adaptive sampling misses.
set terminal pngcairo size 900,480 font 'DejaVu Sans,11' noenhanced
set output dir.'/acne.png'
set title 'Self-intersection: acne on a surface nothing can shadow, moved from the origin'
set logscale x
unset logscale y
set yrange [0:1]
set key top left
set xlabel 'distance from the origin (units)'
set ylabel 'share of pixels with acne'
plot dir.'/acne.csv' using 1:2 title 'naive fixed 1e-4 offset' lw 2, '' using 1:3 title "sandray's offset" lw 2
unset title
set autoscale y

set output dir.'/thin_line.png'
set title 'Adaptive sampling (max level 3, contrast 0.05) and a line 0.2 pixels wide'
unset logscale
set yrange [0:105]
set y2range [0:*]
set ytics nomirror
set y2tics
set xlabel 'samples min (level)'
set ylabel "share of the line's pixels found (%)"
set y2label 'render time (s)'
plot dir.'/thin_line.csv' using 1:($2 * 100) title 'found' lw 2, '' using 1:3 axes x1y2 title 'render time' dt 2 lw 2

# pr.gnuplot - precision against recall over the epsilon sweep (the paper's
# Figure 4), one curve per label, from idxeval's TSV output.
# The macro average is the thick curve; the legend sits right of the plot.
#   gnuplot -e "infile='eval.tsv'; outfile='pr.png'" examples/pr.gnuplot
if (!exists("infile")) infile = 'eval.tsv'
if (!exists("outfile")) outfile = 'pr.png'
# Wide enough for the plot and, right of it, a legend of a dozen labels.
set terminal pngcairo size 960,600 noenhanced
set output outfile
set datafile separator "\t"
set xlabel "recall"
set ylabel "precision"
set xrange [0:1]
set yrange [0:1.05]
# The legend outside the plot, so no curve is hidden under it.
set key outside right top vertical Left reverse noautotitle box
set grid
set title "mocapidx: precision/recall over epsilon (leave-one-out)"
labels = system("awk -F'\t' '$1 == \"sweep\" && $3 != \"label\" { print $3 }' " . infile . " | sort -u")
plot for [l in labels] \
    "< awk -F'\t' -v l='" . l . "' '$1 == \"sweep\" && $3 == l { print $5 \"\\t\" $4 }' " . infile \
    using 1:2 with linespoints lw (l eq "macro" ? 3 : 1) title l

#!/usr/bin/env bash
# paper.sh - reruns every covariance analysis of docs/PAPER.md, writes its
# figures (docs/figures/*.png) and the page itself. Usage: paper.sh COVAN_BIN
# (make paper). Nothing here is tuned: the nominal grades, the simulator's
# default profiles and the plan builders' default durations.
set -euo pipefail
COVAN=${1:-build/double/covan/covan}
OUT=build/paper
FIG=docs/figures
mkdir -p "$OUT" "$FIG"
export LC_ALL=C

run() { # name args... : table in $OUT/name.txt, Markdown in $OUT/name.md, CSV
    local n=$1; shift
    "$COVAN" "$@" --csv "$OUT/$n.csv" --md > "$OUT/$n.md"
}
col() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
speed() { sed -n 's/.*: \([0-9.]*\) simulated h per s/\1/p' "$OUT/$1.md"; }
plan_s() { sed -n 's/.*(plan \([0-9.]*\) s).*/\1/p' "$OUT/$1.md"; }
nok() { sed -n 's/^temperature coefficients >= 10x: \([0-9]*\) of.*/\1/p' "$OUT/$1.md"; }
worst() { sed -n 's/.*worst temperature coefficient: \(.*\)$/\1/p' "$OUT/$1.md"; }
# limiting parameter over all 36, its ratio and its most correlated partner:
# "name ratio partner corr" (the "why")
why() { local l r; l=$(sed -n 's/.*limiting parameter: \([^ ]*\) (ratio \([0-9.]*\)).*/\1/p' "$OUT/$1.md")
        r=$(sed -n 's/.*limiting parameter: \([^ ]*\) (ratio \([0-9.]*\)).*/\2/p' "$OUT/$1.md")
        echo "$l $r $(grep "^| $l |" "$OUT/$1.md" | awk -F'|' '{s = $8; gsub(/^ +| +$/, "", s); print s}')"; }
# final sigma of parameter $2 in run $1 (last CSV row)
final() { local c; c=$(col "$OUT/$1.csv" "$2"); tail -1 "$OUT/$1.csv" | cut -d, -f"$c"; }
TC="acc.bias_tc.x acc.bias_tc.y acc.bias_tc.z acc.scale_tc.x acc.scale_tc.y acc.scale_tc.z gyro.bias_tc.x gyro.bias_tc.y gyro.bias_tc.z gyro.scale_tc.x gyro.scale_tc.y gyro.scale_tc.z gyro.bias_tdot.x gyro.bias_tdot.y gyro.bias_tdot.z"

echo "paper: main runs" >&2
run sh3 --grade nav --rate 10 --plan three-cycles --profile self-heating --every 5
run ch3 --grade nav --rate 10 --plan three-cycles --profile chamber --every 5
run ma_fast --grade nav --rate 10 --plan multi-axis --fast-axis-change 1 --profile self-heating --every 5
run ma_slow --grade nav --rate 10 --plan multi-axis --fast-axis-change 0 --profile self-heating --every 5
run ma_fast_ch --grade nav --rate 10 --plan multi-axis --fast-axis-change 1 --profile chamber --every 5
for p in single-exp ramp constant; do
    run deg_$p --grade nav --rate 10 --plan three-cycles --profile $p --every 5
    run degma_$p --grade nav --rate 10 --plan multi-axis --fast-axis-change 1 --profile $p --every 5
done

# ---- conclusion 2: time for the chamber to reach the self-heating accuracy
# (a) within the same plan: first time each chamber sigma <= the self-heating final sigma
reach() { # ref run, test run -> lines "name t" (t = -1: never)
    local ref=$1 tst=$2 n c f
    for n in $TC; do
        f=$(final "$ref" "$n"); c=$(col "$OUT/$tst.csv" "$n")
        awk -F, -v c="$c" -v f="$f" -v n="$n" 'NR > 1 && $c <= f && !d {print n, $1; d = 1}
            END {if (!d) print n, -1}' "$OUT/$tst.csv"
    done
}
reach sh3 ch3 > "$OUT/reach_ch3.txt"
# (b) the shortest chamber three-cycles plan (rotation length scanned) whose
# final sigmas all meet the self-heating plan's final sigmas
: > "$OUT/scan_ch.txt"; : > "$OUT/scan_ch_why.txt"
for tr in 30 45 60 90 120 150 180 240 300; do
    n=scan_ch_$tr
    "$COVAN" --plan three-cycles --profile chamber --t-rotate $tr --every 60 --csv "$OUT/$n.csv" --md > "$OUT/$n.md"
    ok=1; okg=1; fails=""; for p in $TC; do
        a=$(final $n "$p"); b=$(final sh3 "$p")
        if ! awk -v a="$a" -v b="$b" 'BEGIN {exit !(a <= b)}'; then
            ok=0; fails="$fails $p"
            case $p in gyro.*) okg=0 ;; esac
        fi
    done
    echo "$tr $(plan_s $n) $ok $okg${fails:+ }${fails# }" >> "$OUT/scan_ch.txt"
    echo "$tr $(why $n)" >> "$OUT/scan_ch_why.txt"
done

# ---- optimiser: shortest plan of each family meeting ">= 10x for every
# temperature coefficient" (grid search over the segment durations)
echo "paper: optimiser grid" >&2
: > "$OUT/opt.txt"
for prof in self-heating chamber; do
    for tr in 60 120 180 300 450 600 900; do
        n=opt3_${prof}_$tr
        "$COVAN" --plan three-cycles --profile $prof --t-rotate $tr --every 600 --md > "$OUT/$n.md"
        echo "$prof three-cycles t_rotate=$tr $(plan_s $n) $(nok $n) $(worst $n) $(why $n)" >> "$OUT/opt.txt"
    done
    for trm in 30 60 120; do
        for nb in 2 4 6 8; do
            n=optm_${prof}_${trm}_$nb
            "$COVAN" --plan multi-axis --profile $prof --t-rotate-multi $trm --blocks $nb --every 600 --md > "$OUT/$n.md"
            echo "$prof multi-axis t_rotate_multi=$trm,blocks=$nb $(plan_s $n) $(nok $n) $(worst $n) $(why $n)" >> "$OUT/opt.txt"
        done
    done
done

# ---- Monte Carlo consistency: noisy runs (drawn truth, grade noise) through
# the library (bench/report_accuracy, the same plan), errors against covan's
# sigmas
REPORT=${REPORT:-build/double/bench/report_accuracy}
NMC=${NMC:-48}
if [ -x "$REPORT" ]; then
    echo "paper: Monte Carlo ($NMC seeds per regime)" >&2
    rm -f "$OUT"/mc_*.txt
    for prof in self-heating chamber; do
        seq 1 "$NMC" | nice xargs -P "${JOBS:-2}" -I{} sh -c "$REPORT nav noisy {} $prof > $OUT/mc_${prof}_{}.txt"
    done
fi

# ---- Monte Carlo through the real chain (sc_gen -> host_sim) and the plan
# optimiser: make montecarlo / make planopt write build/paper/mc_host_*.md
# and planopt_*.txt; with SC_GEN, HOST_SIM, COVAN_MC (COVAN_OPT) set (make
# paper sets them) they are rerun here when MC_RUNS > 0 (PLANOPT=1), else
# the results already in build/paper are used (their first lines say how
# they were made).
if [ "${MC_RUNS:-0}" -gt 0 ] && [ -x "${SC_GEN:-}" ] && [ -x "${HOST_SIM:-}" ] && [ -x "${COVAN_MC:-}" ]; then
    echo "paper: Monte Carlo through sc_gen -> host_sim ($MC_RUNS seeds per regime)" >&2
    bash tools/covan/montecarlo.sh "$SC_GEN" "$HOST_SIM" "$COVAN_MC" "$OUT" "$MC_RUNS" self-heating chamber
fi
if [ "${PLANOPT:-0}" = 1 ] && [ -x "${COVAN_OPT:-}" ]; then
    echo "paper: plan optimiser" >&2
    bash tools/covan/planopt.sh "$COVAN" "$COVAN_OPT" "$OUT"
fi

# ---- figures ------------------------------------------------------------
echo "paper: figures" >&2
panels() { # run title png
    local f="$OUT/$1.csv"
    local c1 c2 c3 ct
    gnuplot <<GP
set terminal pngcairo size 1000,800 font ",9" noenhanced
set output "$FIG/$3"
set datafile separator ","
set key autotitle columnhead
set multiplot layout 2,2 title "$2"
set grid
set xlabel "t, s"
set title "(a) temperature (lines) and dT/dt (dots, right axis)"
set ylabel "T, C"; set y2label "dT/dt, C/s"; set y2tics; set key bottom right font ",7"
plot for [i=2:7] "$f" using 1:i with lines, for [i=8:13] "$f" using 1:i axes x1y2 with dots notitle
unset y2tics; unset y2label
set title "(b) table rate"
set ylabel "deg/s"; set key top right
plot "$f" using 1:14 with lines title "axis 0", "$f" using 1:15 with lines title "axis 1"
set title "(c) sigma / sigma0, bias temperature coefficients"
set logscale y; set ylabel "sigma / sigma0"; set key bottom left
c1=$(col "$f" acc.bias_tc.x); c2=$(col "$f" gyro.bias_tc.x)
plot for [i=0:2] "$f" using 1:(column(c1+i)/20.0) with lines title columnhead(c1+i), \
     for [i=0:2] "$f" using 1:(column(c2+i)/0.1) with lines title columnhead(c2+i), 0.1 with lines dt 2 lc rgb "black" title "10x"
set title "(d) sigma / sigma0, gyro.bias_tdot"
c3=$(col "$f" gyro.bias_tdot.x)
set yrange [0.03:1.1]
plot for [i=0:2] "$f" using 1:(column(c3+i)/30.0) with lines title columnhead(c3+i), 0.1 with lines dt 2 lc rgb "black" title "10x"
unset multiplot
GP
}
panels sh3 "nav grade, 10 deg/s, three cycles, self-heating" fig_self_heating.png
panels ch3 "nav grade, 10 deg/s, three cycles, chamber" fig_chamber.png

cmp() { # png title ylabel param sigma0 runs...
    local png=$1 title=$2 par=$3 s0=$4; shift 4
    local plots="" r c
    for r in "$@"; do
        c=$(col "$OUT/$r.csv" "$par")
        plots="$plots${plots:+, }\"$OUT/$r.csv\" using 1:(\$$c/$s0) with lines title \"$r\""
    done
    gnuplot <<GP
set terminal pngcairo size 700,450 font ",9" noenhanced
set output "$FIG/$png"
set datafile separator ","
set grid; set logscale y
set xlabel "t, s"; set ylabel "sigma / sigma0"; set yrange [*:1.5]; set key bottom left
set title "$title"
plot $plots, 0.1 with lines dt 2 lc rgb "black" title "10x"
GP
}
cmp fig_c1_scale_tc_z.png "self-heating: gyro.scale_tc.z, fast vs slow axis change" gyro.scale_tc.z 10 ma_fast ma_slow sh3
cmp fig_c1_bias_tdot_z.png "self-heating: gyro.bias_tdot.z, fast vs slow axis change" gyro.bias_tdot.z 30 ma_fast ma_slow sh3
cmp fig_c2_bias_tdot_z.png "gyro.bias_tdot.z: self-heating vs chamber" gyro.bias_tdot.z 30 sh3 ch3 ma_fast ma_fast_ch
cmp fig_deg_bias_tdot_x.png "gyro.bias_tdot.x by temperature profile (three cycles)" gyro.bias_tdot.x 30 sh3 ch3 deg_single-exp deg_ramp deg_constant
cmp fig_deg_bias_tc_x.png "gyro.bias_tc.x by temperature profile (three cycles)" gyro.bias_tc.x 0.1 sh3 ch3 deg_single-exp deg_ramp deg_constant

echo "paper: page" >&2
# the optimiser's answer: the shortest plan of the grid meeting the target
best=$(awk '$5 == 15' "$OUT/opt.txt" | sort -k4,4n | head -1)
if [ -n "$best" ]; then
    set -- $best
    args=$(echo "$3" | tr ',' '\n' | sed 's/_/-/g; s/^blocks=/--blocks /; s/^\(t-[a-z-]*\)=/--\1 /' | tr '\n' ' ')
    { echo "# $best"; echo "# covan --profile $1 --plan $2 $args --print-plan"
      "$COVAN" --profile "$1" --plan "$2" $args --print-plan --quiet | grep -v "simulated h per s"; } > "$OUT/opt_plan.txt"
else
    echo "no plan of the grid meets the target" > "$OUT/opt_plan.txt"
fi
bash tools/covan/paper_page.sh "$OUT" > docs/PAPER.md
echo "paper: docs/PAPER.md and $FIG/ written" >&2

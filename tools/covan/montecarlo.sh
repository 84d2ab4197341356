#!/usr/bin/env bash
# montecarlo.sh - the consistency Monte Carlo through the real chain: for
# seeds 1..RUNS, sc_gen --log (nav grade, the paper's three-cycles plan, the
# profile) -> host_sim --log --out run.json; then covan_mc compares the
# errors (estimate - truth) with covan's sigmas for the same plan.
#   make montecarlo MC_RUNS=N MC_PROFILES="self-heating chamber"
# Usage: montecarlo.sh SC_GEN HOST_SIM COVAN_MC OUTDIR RUNS PROFILE...
# Output: OUTDIR/mc_host_<profile>.md (tables, SUMMARY and OUTSIDE lines),
# OUTDIR/mc_host_<profile>/run_<seed>.json. MC_RESUME=1 keeps the runs
# already there (same options assumed). One run at a time (nice).
set -euo pipefail
GEN=$1 HS=$2 MC=$3 OUT=$4 RUNS=$5
shift 5
export LC_ALL=C
PLAN="--grade nav --plan three-cycles"
mkdir -p "$OUT"
for prof in "$@"; do
    d=$OUT/mc_host_$prof
    [ "${MC_RESUME:-0}" = 1 ] || rm -rf "$d"
    mkdir -p "$d"
    log=$d/tmp.lcmlog
    t0=$(date +%s.%N)
    n=0
    for seed in $(seq 1 "$RUNS"); do
        j=$d/run_$seed.json
        [ -s "$j" ] && continue
        nice "$GEN" --log "$log" $PLAN --profile "$prof" --seed "$seed" --quiet
        nice "$HS" --log "$log" --out "$j.tmp" > /dev/null 2> "$d/host_sim.err"
        mv "$j.tmp" "$j"
        n=$((n + 1))
    done
    rm -f "$log"
    t1=$(date +%s.%N)
    per=$(awk -v a="$t0" -v b="$t1" -v n="$n" 'BEGIN {printf "%.2f", n ? (b - a) / n : 0}')
    echo "montecarlo: $prof: $n new runs, $per s per run (sc_gen + host_sim)" >&2
    {
        echo "# sc_gen --log L $PLAN --profile $prof --seed 1..$RUNS; host_sim --log L --out J; $per s per run"
        nice "$MC" $PLAN --profile "$prof" --md --label "$prof" $(ls "$d"/run_*.json | sort -t_ -k3,3n)
    } > "$OUT/mc_host_$prof.md"
    grep -E '^(SUMMARY|OUTSIDE)' "$OUT/mc_host_$prof.md" | sed "s/^/montecarlo: $prof: /" >&2
done

#!/usr/bin/env bash
# accuracy.sh - accuracy table of each grade (GRADES, default "nav mems") in
# both temperature regimes:
# sc_gen -> log -> host_sim for several seeds (default three-cycle plan),
# each parameter group's error/sigma pooled over the seeds (RMS, largest)
# and its final sigma/a priori sigma (range).
# Usage: host_sim/accuracy.sh BUILD_HOST_DIR WORK_DIR [SEEDS...]
set -u
bin=$1
work=$2
shift 2
seeds=${*:-1 2 3}
mkdir -p "$work"
for grade in ${GRADES:-nav mems}; do
for prof in self-heating chamber; do
    for seed in $seeds; do
        "$bin/sc_gen" --log "$work/acc.lcmlog" --grade "$grade" --profile "$prof" --seed "$seed" \
            --quiet || exit 1
        "$bin/host_sim" --log "$work/acc.lcmlog" --grade "$grade" 2>/dev/null |
            sed -n '/^  group/,/^  all/p' | grep -v '^  group'
    done | awk -v prof="$prof" -v seeds="$seeds" -v grade="$grade" '
        { g = $1; if (!(g in n)) { order[++k] = g; lo[g] = 1e99; hi[g] = 0 }
          n[g] += $2; ss[g] += $2 * $3 * $3; if ($4 > mx[g]) mx[g] = $4
          if ($1 != "all") { if ($5 < lo[g]) lo[g] = $5; if ($7 > hi[g]) hi[g] = $7 } }
        END {
          printf "%s grade, %s, seeds %s: error/sigma pooled over the seeds\n", grade, prof, seeds
          printf "  %-16s %4s %12s %13s   %s\n", "group", "n", "rms err/sig", "max |err/sig|", "sigma/sigma0 (min .. max)"
          for (i = 1; i <= k; i++) { g = order[i]
            printf "  %-16s %4d %12.2f %13.2f", g, n[g], sqrt(ss[g] / n[g]), mx[g]
            if (g != "all") printf "   %.3g .. %.3g", lo[g], hi[g]
            printf "\n" } }'
done
rm -f "$work/acc.lcmlog"
done

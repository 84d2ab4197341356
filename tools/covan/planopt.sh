#!/usr/bin/env bash
# planopt.sh - the plan optimiser's runs of docs/PAPER.md (make planopt):
# the shortest plan meeting each target, against the paper's plan.
# Usage: planopt.sh COVAN COVAN_OPT OUTDIR [extra covan_opt options]
#   chamber_tc10   chamber, every temperature coefficient >= 10x
#   chamber_all10  chamber, every parameter >= 10x (one order refined)
#   sh_tc10        self-heating, every temperature coefficient >= 10x
#                  (no plan meets it: orders of 3 cycles and sc_gen's
#                  families only, to show the best margin)
#   sh_tcref       self-heating, every temperature coefficient at least as
#                  good as with the paper's plan (its covan --write-sigmas)
# Output: OUTDIR/planopt_<name>.txt (covan_opt's report), .log (progress).
set -euo pipefail
COVAN=$1 OPT=$2 OUT=$3
shift 3
export LC_ALL=C
mkdir -p "$OUT"
nice "$COVAN" --profile self-heating --write-sigmas "$OUT/sh3.sig" --quiet > /dev/null
grep -E '^(acc.bias_tc|acc.scale_tc|gyro.bias_tc|gyro.scale_tc|gyro.bias_tdot)\.' "$OUT/sh3.sig" > "$OUT/sh3_tc.sig"
run() { # name args...
    local n=$1 t0 t1; shift
    echo "planopt: $n" >&2
    t0=$(date +%s)
    nice "$OPT" "$@" --log "$OUT/planopt_$n.log" > "$OUT/planopt_$n.txt"
    t1=$(date +%s)
    echo "planopt: $n: $((t1 - t0)) s; $(grep -E '^(free|gen) ' "$OUT/planopt_$n.txt" | cut -c1-80 | paste -sd';' -)" >&2
}
run chamber_tc10 --profile chamber --target tc10 "$@"
run chamber_all10 --profile chamber --target all10 --top 1 "$@"
run sh_tc10 --profile self-heating --target tc10 --max-len 3 --no-insert --no-descent "$@"
run sh_tcref --profile self-heating --target "$OUT/sh3_tc.sig" --max-len 3 --top 1 "$@"

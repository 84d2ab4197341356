#!/usr/bin/env bash
# soak.sh HOURS - float32 vs double soak (make soak): both grades, a plan of
# HOURS simulated hours. Fails if D lost positivity (or an estimate became
# non-finite) in any build, or, for either grade, a float estimate differs
# from the double one by more than 0.2 of its sigma or a float sigma by more
# than 2 %. (The MEMS comparison was not gated while the double build
# diverged on long MEMS runs, finding F4 of docs/RELIABILITY.md; since the
# MEMS changes of docs/MODEL-NOTES.md it does not.)
set -u
hours=${1:-3}
out=build/reliability-soak
mkdir -p "$out"
st=0
for g in nav mems; do
    for r in double float; do
        ( time build/$r/reliability/soak_run $g "$hours" > "$out/$g-$r.txt" ) 2> "$out/$g-$r.time" &
    done
    wait
    for r in double float; do
        head -1 "$out/$g-$r.txt"
        grep -q 'bad_D 0 ' "$out/$g-$r.txt" || { echo "soak: $g $r lost positive definiteness"; st=1; }
        echo "  wall: $(grep real "$out/$g-$r.time" | awk '{print $2}')"
    done
    paste <(grep -v '^#' "$out/$g-double.txt") <(grep -v '^#' "$out/$g-float.txt") | awk -v g=$g '
        { dv = ($6 - $2) / $3; if (dv < 0) dv = -dv; ds = ($7 - $3) / $3; if (ds < 0) ds = -ds;
          if (dv > wv) { wv = dv; nv = $1 } if (ds > ws) { ws = ds; ns = $1 }
          e = ($2 - $4) / $3; if (e < 0) e = -e; if (e > we) we = e }
        END { printf "  %s float vs double: max |dvalue|/sigma %.4f (%s), max |dsigma|/sigma %.5f (%s); double max |err|/sigma %.2f\n", g, wv, nv, ws, ns, we;
              exit (wv > 0.2 || ws > 0.02) }' || { echo "soak: $g float differs from double beyond tolerance"; st=1; }
done
[ $st -eq 0 ] && echo "soak: passed ($hours h, nav and mems)" || echo "soak: FAILED"
exit $st

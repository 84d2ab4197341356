#!/usr/bin/env bash
# The bench gate (make bench): every measured number beside its baseline,
# with the ratio, and the goals of docs/FIRMWARE.md checked.
#
#   bench_gate.sh BASELINE GOALS CURRENT
#       BASELINE: bench/baseline.txt; GOALS: bench/goals.txt; CURRENT: the
#       "key value unit" lines just measured (SC_BENCH_KV of make bench).
#       Prints one row per key (baseline, current, current/baseline, unit,
#       goal and verdict), then the gate's outcome. Exit status 1 if a goal
#       is missed or a key named by a goal (not a 'prefix*' one: public
#       entries may come and go) was not measured; a change against
#       the baseline alone never fails (the baseline is a record, not a
#       goal: make bench-baseline rewrites it).
#   bench_gate.sh --write BASELINE CURRENT
#       Writes BASELINE from CURRENT, with the header that says how.
#
# Only instruction counts and byte sizes are compared, never wall-clock
# time.
set -u
if [ "${1:-}" = "--write" ]; then
    [ $# -eq 3 ] || { echo "usage: bench_gate.sh --write BASELINE CURRENT" >&2; exit 2; }
    out=$2
    cur=$3
    [ -s "$cur" ] || { echo "bench_gate.sh: $cur is empty (nothing measured)" >&2; exit 2; }
    {
        echo "# bench/baseline.txt - the measured numbers of selfcal, one home for each."
        echo "# Regenerate with: make bench-baseline (measures, then rewrites this file;"
        echo "# review the diff and commit it). make bench compares a fresh measurement"
        echo "# with this file and with the goals of bench/goals.txt."
        echo "#"
        echo "# Format: one 'key value unit' per line. Keys:"
        echo "#   m4.O2.K, m4.Os.K   Cortex-M4F under QEMU mps2-an386 -icount shift=0, instructions"
        echo "#                      per call of bench/bench_target.c kernel K (SysTick, mean of"
        echo "#                      TARGET_BENCH_CALLS)"
        echo "#   x86.f32.K          the same kernel on the host, float32 build, callgrind Ir per call"
        echo "#   x86.double.B.K     bench/B.c kernel K, host double build, callgrind Ir per call"
        echo "#   text/data/bss.O2|Os  libselfcal.a for the Cortex-M4F, sum over objects"
        echo "#   linked.text/data.O2|Os  the library with what it pulls in from libm/libc/libgcc"
        echo "#   ram.T              sizeof(T) on the target (arm-none-eabi-gcc)"
        echo "#   stack.E            worst-case stack of public entry E, -O2, feasible paths"
        echo "#   stack_allpaths.E   the same over every call path"
        echo "#   speedup.B.K        bench/B.c: K's baseline kernel's count over K's (times cheaper)"
        lib_rev=$(git log -1 --format=%h -- lib 2>/dev/null || echo '?')
        git diff --quiet HEAD -- lib 2>/dev/null || lib_rev="$lib_rev + uncommitted changes"
        echo "# Measured on lib/ as of $lib_rev (tree $(git describe --always --dirty 2>/dev/null || echo '?')) with" \
             "$(arm-none-eabi-gcc -dumpversion 2>/dev/null | sed 's/^/arm-none-eabi-gcc /')," \
             "$(gcc -dumpversion 2>/dev/null | sed 's/^/gcc /'), $(valgrind --version 2>/dev/null)," \
             "$(qemu-system-arm --version 2>/dev/null | head -1 | sed 's/ (.*//')."
        awk 'NF >= 3 && !seen[$1]++ {print $1, $2, $3}' "$cur"
    } >"$out.tmp" && mv "$out.tmp" "$out"
    echo "bench_gate.sh: wrote $out ($(grep -vc '^#' "$out") values)"
    exit 0
fi
if [ $# -ne 3 ]; then
    echo "usage: bench_gate.sh BASELINE GOALS CURRENT | --write BASELINE CURRENT" >&2
    exit 2
fi
base=$1
goals=$2
cur=$3
for f in "$base" "$goals" "$cur"; do
    [ -r "$f" ] || { echo "bench_gate.sh: cannot read $f" >&2; exit 2; }
done
echo
echo "=== bench gate: measured now against $base (ratio = now / baseline), goals from $goals ==="
awk -v BASE="$base" -v GOALS="$goals" '
function goal_of(k,   i, g) {
    for (i = 1; i <= ng; i++) {
        g = gkey[i]
        if (g == k || (substr(g, length(g)) == "*" && index(k, substr(g, 1, length(g) - 1)) == 1))
            return i
    }
    return 0
}
BEGIN {
    while ((getline l < GOALS) > 0) {
        if (l ~ /^[ \t]*(#|$)/) continue
        split(l, f, " ")
        ng++; gkey[ng] = f[1]; gop[ng] = f[2]; glim[ng] = f[3] + 0
    }
    while ((getline l < BASE) > 0) {
        if (l ~ /^[ \t]*(#|$)/) continue
        split(l, f, " ")
        if (!(f[1] in bval)) { order[++nk] = f[1]; bval[f[1]] = f[2]; unit[f[1]] = f[3] }
    }
}
NF >= 3 && !($1 in cval) {
    cval[$1] = $2; unit[$1] = $3
    if (!($1 in bval)) order[++nk] = $1
}
END {
    printf "%-40s %12s %12s %7s  %-10s %s\n", "key", "baseline", "now", "ratio", "unit", "goal"
    for (i = 1; i <= nk; i++) {
        k = order[i]
        b = (k in bval) ? bval[k] : "-"
        c = (k in cval) ? cval[k] : "-"
        ratio = "-"
        if (b != "-" && c != "-") ratio = (b + 0 == 0) ? ((c + 0 == 0) ? "1.0000" : "new") : sprintf("%.4f", c / b)
        if (b == "-") ratio = "new"
        v = ""
        g = goal_of(k)
        if (g) {
            ngoal++
            if (c == "-" && substr(gkey[g], length(gkey[g])) == "*") {
                ngoal--; v = "(not measured now: gone?)"
            } else if (c == "-") {
                v = gop[g] " " glim[g] " NOT MEASURED"; miss++; missed = missed "\n  NOT MEASURED " k
            } else if ((gop[g] == "<=" && c + 0 <= glim[g]) || (gop[g] == ">=" && c + 0 >= glim[g])) {
                v = gop[g] " " glim[g] " met"; met++
            } else {
                v = sprintf("%s %d MISSED by %d", gop[g], glim[g], c - glim[g] > 0 ? c - glim[g] : glim[g] - c)
                miss++; missed = missed sprintf("\n  MISSED %s = %s %s, goal %s %s", k, c, unit[k], gop[g], glim[g])
            }
        }
        if (c == "-" && !g) v = "(not measured now: gone?)"
        printf "%-40s %12s %12s %7s  %-10s %s\n", k, b, c, ratio, unit[k], v
        if (b != "-" && c != "-" && b + 0 != c + 0) changed++
    }
    printf "\nbench gate: %d values, %d differ from the baseline (information only); %d goals: %d met, %d missed%s\n",
        nk, changed, ngoal, met, miss, missed
    if (miss) printf "bench gate: FAILED - %d goal(s) of bench/goals.txt (docs/FIRMWARE.md) missed\n", miss
    else printf "bench gate: PASSED - every goal of bench/goals.txt (docs/FIRMWARE.md) met\n"
    exit miss ? 1 : 0
}
' "$cur"

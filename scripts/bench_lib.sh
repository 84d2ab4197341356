# scripts/bench_lib.sh - sourced by the bench and size scripts: where their
# measured numbers go and where their goals come from (one home each).
#
#   bench_kv KEY VALUE UNIT   appends "KEY VALUE UNIT" to $SC_BENCH_KV if it
#                             is set (make bench / make bench-baseline set it;
#                             scripts/bench_gate.sh compares the file with
#                             bench/baseline.txt and bench/goals.txt)
#   bench_goal KEY            the limit of KEY in bench/goals.txt (a goal key
#                             ending in '*' covers every key it starts), or
#                             nothing if KEY has no goal
# Environment: SC_BENCH_KV, SC_BENCH_GOALS (default: bench/goals.txt of this
# checkout, wherever the caller runs).
SC_BENCH_GOALS=${SC_BENCH_GOALS:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/bench/goals.txt}

bench_kv() {
    if [ -n "${SC_BENCH_KV:-}" ]; then
        printf '%s %s %s\n' "$1" "$2" "$3" >>"$SC_BENCH_KV"
    fi
    return 0
}

bench_goal() {
    awk -v k="$1" '
        /^[ \t]*(#|$)/ { next }
        {
            g = $1
            if (g == k || (substr(g, length(g)) == "*" && index(k, substr(g, 1, length(g) - 1)) == 1)) {
                print $3
                exit
            }
        }' "$SC_BENCH_GOALS"
}

#!/usr/bin/env bash
# Instruction counts of every benchmark kernel, side by side, with ratios.
#
# Usage: scripts/bench.sh BUILD_DIR     (make bench calls it after building
#        BUILD_DIR/bench/bench_*)
#
# Counts come from valgrind's callgrind (deterministic, independent of the
# machine's load); nothing here ever looks at wall-clock time. Each bench
# binary describes its kernels and runs one of them on request:
#   bench_x --list      -> lines "name<TAB>baseline|-<TAB>goal|-<TAB>description"
#   bench_x NAME CALLS  -> runs NAME CALLS times, toggling callgrind
#                          collection on around each call only
# (see bench/bench_harness.h). A new bench/bench_*.c that follows this protocol
# adds its rows to the table without any change here. A kernel's ratio is
# baseline instructions / kernel instructions ("x cheaper"); a goal G means
# the ratio must be >= G, and the table says whether it is met; the goals
# live in bench/goals.txt as speedup.<binary>.<kernel> (a goal in the
# --list line is still honoured where goals.txt has none). Baselines are
# looked up among the kernels of the same binary.
#
# With SC_BENCH_KV=FILE, each kernel's count is also appended to FILE as
# "x86.<build dir name>.<binary>.<kernel> N instr/call", and each ratio as
# "speedup.<binary>.<kernel> R x" (scripts/bench_lib.sh).
#
# Environment: BENCH_CALLS (calls per kernel, default 10).
# Exit status: 0 all goals met, 1 a goal missed or a kernel failed,
# 2 valgrind missing or bad usage.
set -u
. "$(dirname "$0")/bench_lib.sh"

build=${1:-}
calls=${BENCH_CALLS:-10}
if [ -z "$build" ]; then
    echo "usage: scripts/bench.sh BUILD_DIR" >&2
    exit 2
fi
if ! command -v valgrind >/dev/null 2>&1; then
    echo "bench.sh: valgrind is not installed, so no instruction counts can be measured." >&2
    echo "bench.sh: install it (Debian: apt-get install valgrind, or run scripts/prereqs.sh)." >&2
    exit 2
fi

shopt -s nullglob
bins=()
for b in "$build"/bench/bench_*; do
    [ -x "$b" ] && [ -f "$b" ] && bins+=("$b")
done
if [ "${#bins[@]}" -eq 0 ]; then
    echo "bench.sh: no bench binaries in $build/bench (run make bench)" >&2
    exit 2
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

declare -A ir
rows=()
status=0
for bin in "${bins[@]}"; do
    bname=$(basename "$bin")
    if ! "$bin" --list >"$tmp/list" 2>"$tmp/err"; then
        echo "bench.sh: $bname --list failed:" >&2
        cat "$tmp/err" >&2
        status=1
        continue
    fi
    while IFS=$'\t' read -r name baseline goal desc; do
        [ -z "$name" ] && continue
        out="$tmp/cg.$bname.$name"
        if ! valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$out" \
                "$bin" "$name" "$calls" >"$tmp/log" 2>&1; then
            echo "bench.sh: $bname $name failed under callgrind:" >&2
            tail -5 "$tmp/log" >&2
            status=1
            continue
        fi
        total=$(sed -n 's/^totals: *\([0-9][0-9]*\).*/\1/p' "$out" | tail -1)
        [ -z "$total" ] && total=$(sed -n 's/^summary: *\([0-9][0-9]*\).*/\1/p' "$out" | tail -1)
        total=${total:-0}
        if [ "$total" -eq 0 ]; then
            echo "bench.sh: callgrind counted 0 instructions for $bname $name: was it built" >&2
            echo "bench.sh: without <valgrind/callgrind.h> (package valgrind)? No count." >&2
            status=1
            continue
        fi
        ir["$bname:$name"]=$((total / calls))
        bench_kv "x86.$(basename "$build").$bname.$name" "$((total / calls))" instr/call
        rows+=("$bname"$'\t'"$name"$'\t'"$baseline"$'\t'"$goal"$'\t'"$desc")
    done <"$tmp/list"
done

echo "Instruction counts (valgrind $(valgrind --version | sed 's/^valgrind-//'), callgrind Ir per call," \
     "mean of $calls calls, build $build)"
printf '%-20s %14s  %-16s %9s  %-14s %s\n' "kernel" "instr/call" "baseline" "ratio" "goal" "what"
for row in "${rows[@]}"; do
    IFS=$'\t' read -r bname name baseline goal desc <<<"$row"
    n=${ir["$bname:$name"]}
    ratio="-"
    verdict=""
    if [ "$baseline" != "-" ]; then
        b=${ir["$bname:$baseline"]:-}
        if [ -n "$b" ]; then
            ratio=$(awk -v b="$b" -v n="$n" 'BEGIN { printf "%.1fx", b / n }')
            bench_kv "speedup.$bname.$name" "$(awk -v b="$b" -v n="$n" 'BEGIN { printf "%.2f", b / n }')" x
            g=$(bench_goal "speedup.$bname.$name")
            [ -n "$g" ] && goal=$g
            if [ "$goal" != "-" ]; then
                if awk -v b="$b" -v n="$n" -v g="$goal" 'BEGIN { exit !(b / n >= g) }'; then
                    verdict=">=${goal}x met"
                else
                    verdict=">=${goal}x MISSED"
                    status=1
                fi
            fi
        else
            ratio="(no $baseline)"
        fi
    fi
    printf '%-20s %14s  %-16s %9s  %-14s %s\n' "$name" "$n" "$baseline" "$ratio" "$verdict" "$desc"
done
echo "ratio = baseline instructions / kernel instructions (how many times cheaper)."
exit $status

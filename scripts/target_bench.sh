#!/usr/bin/env bash
# Host and target instruction counts of the firmware's per-call work, side
# by side (make target-bench). Both sides run bench/bench_target.c on the
# same records (the e2e experiment) from the same snapshots:
#   host    TARGET_BUILD/host-f32/bench_target, the float32 host build, under
#           valgrind --tool=callgrind with scripts/bench.sh's protocol
#           (--list, then NAME CALLS with collection toggled around each call);
#   target  TARGET_BUILD/bench_target_O2.elf and _Os.elf under QEMU
#           -icount shift=0 (SysTick = one tick per 40 instructions).
# Then the goals of bench/goals.txt for the M4 -O2 counts (IMU sample,
# filter cycle at n = 39) and the CPU share at 100 Hz IMU + 10 Hz
# filter on a 168 MHz Cortex-M4 for an assumed cycles-per-instruction.
#
# Usage: scripts/target_bench.sh TARGET_BUILD "QEMU COMMAND"
# Environment: BENCH_CALLS (host calls per kernel, default 10),
#   TARGET_BENCH_CALLS (target calls per kernel, default 50),
#   CPI (cycles per instruction assumed for the share, default 1.5),
#   CPU_HZ (default 168000000), SC_BENCH_KV (FILE: every count is appended
#   as "m4.O2.<kernel>", "m4.Os.<kernel>", "x86.f32.<kernel>" N instr/call).
# Exit status: 0 goals met, 1 a goal missed or a run failed, 2 bad usage or
# valgrind/QEMU missing.
set -u
. "$(dirname "$0")/bench_lib.sh"
T=${1:-}
qemu=${2:-qemu-system-arm -M mps2-an386 -nographic -icount shift=0}
calls=${BENCH_CALLS:-10}
tcalls=${TARGET_BENCH_CALLS:-50}
cpi=${CPI:-1.5}
hz=${CPU_HZ:-168000000}
if [ -z "$T" ]; then
    echo "usage: scripts/target_bench.sh TARGET_BUILD [\"QEMU COMMAND\"]" >&2
    exit 2
fi
host=$T/host-f32/bench_target
for f in "$host" "$T/bench_target_O2.elf" "$T/bench_target_Os.elf" "$T/e2e_stream.bin"; do
    if [ ! -e "$f" ]; then
        echo "target_bench.sh: $f is missing (run make target-bench)" >&2
        exit 2
    fi
done
if ! command -v valgrind >/dev/null 2>&1; then
    echo "target_bench.sh: valgrind is not installed (Debian: apt-get install valgrind)" >&2
    exit 2
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0

# ---- target: one QEMU run per optimisation level --------------------------
declare -A tgt
for o in O2 Os; do
    elf=$T/bench_target_$o.elf
    if ! timeout 300 $qemu -semihosting-config enable=on,target=native,arg="$elf",arg="$T",arg="$tcalls" \
            -kernel "$elf" >"$tmp/q.$o" 2>&1; then
        echo "target_bench.sh: $elf failed under QEMU:" >&2
        tail -5 "$tmp/q.$o" >&2
        status=1
        continue
    fi
    while IFS=$'\t' read -r tag name n _; do
        if [ "$tag" = "BENCH" ]; then
            tgt["$o:$name"]=$n
            bench_kv "m4.$o.$name" "$n" instr/call
        fi
    done <"$tmp/q.$o"
done

# ---- host: callgrind, the bench.sh protocol ----------------------------------
declare -A hst descs
names=()
if ! "$host" --list >"$tmp/list" 2>"$tmp/err"; then
    echo "target_bench.sh: $host --list failed:" >&2
    cat "$tmp/err" >&2
    exit 1
fi
while IFS=$'\t' read -r name _ _ desc; do
    [ -z "$name" ] && continue
    names+=("$name")
    descs["$name"]=$desc
    out=$tmp/cg.$name
    if ! valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$out" \
            "$host" "$name" "$calls" >"$tmp/log" 2>&1; then
        echo "target_bench.sh: $name failed under callgrind:" >&2
        tail -5 "$tmp/log" >&2
        status=1
        continue
    fi
    total=$(sed -n 's/^totals: *\([0-9][0-9]*\).*/\1/p' "$out" | tail -1)
    [ -z "$total" ] && total=$(sed -n 's/^summary: *\([0-9][0-9]*\).*/\1/p' "$out" | tail -1)
    hst["$name"]=$(( ${total:-0} / calls ))
    bench_kv "x86.f32.$name" "${hst[$name]}" instr/call
done <"$tmp/list"

# ---- table --------------------------------------------------------------------
goal_of() {
    local g
    g=$(bench_goal "m4.O2.$1")
    echo "${g:--}"
}
echo "Instructions per call: host x86-64 (callgrind, float32 build, mean of $calls) and"
echo "Cortex-M4F under QEMU -icount shift=0 (SysTick, mean of $tcalls, +-$((80 / tcalls + 1)))"
printf '%-17s %12s %12s %7s %12s %7s  %-14s %s\n' "kernel" "host x86-64" "M4 -O2" "M4/x86" \
    "M4 -Os" "M4/x86" "goal (M4 -O2)" "what"
for name in "${names[@]}"; do
    h=${hst[$name]:-}
    a=${tgt["O2:$name"]:-}
    b=${tgt["Os:$name"]:-}
    ra=-
    rb=-
    [ -n "$h" ] && [ -n "$a" ] && [ "$h" -gt 0 ] && ra=$(awk -v a="$a" -v h="$h" 'BEGIN { printf "%.2f", a / h }')
    [ -n "$h" ] && [ -n "$b" ] && [ "$h" -gt 0 ] && rb=$(awk -v a="$b" -v h="$h" 'BEGIN { printf "%.2f", a / h }')
    g=$(goal_of "$name")
    verdict=""
    if [ "$g" != "-" ]; then
        if [ -z "$a" ]; then
            verdict="<= $g ?"
            status=1
        elif [ "$a" -le "$g" ]; then
            verdict="<= $g met"
        else
            verdict="<= $g MISSED"
            status=1
        fi
    fi
    printf '%-17s %12s %12s %7s %12s %7s  %-14s %s\n' "$name" "${h:--}" "${a:--}" "$ra" "${b:--}" "$rb" \
        "$verdict" "${descs[$name]}"
done

# ---- CPU share at 100 Hz IMU (9 of 10 samples mid-interval, 1 closing),
# 10 Hz temperature and 10 Hz filter cycles --------------------------------------
for o in O2 Os; do
    m=${tgt["$o:imu_sample"]:-}
    c=${tgt["$o:imu_close"]:-}
    t=${tgt["$o:temperature"]:-}
    f=${tgt["$o:filter_cycle"]:-}
    [ -z "$m" ] || [ -z "$c" ] || [ -z "$t" ] || [ -z "$f" ] && continue
    awk -v o="$o" -v m="$m" -v c="$c" -v t="$t" -v f="$f" -v cpi="$cpi" -v hz="$hz" 'BEGIN {
        ips = 90 * m + 10 * c + 10 * t + 10 * f
        printf "-%s: per second %d (90 x %d + 10 x %d closing) + %d (10 x %d temperature) + %d (10 x %d filter) = %d instructions;\n",
            o, 90 * m + 10 * c, m, c, 10 * t, t, 10 * f, f, ips
        printf "     on a %.0f MHz Cortex-M4: %.2f%% of the CPU at CPI %.2f (%.2f%% at CPI 1.0, %.2f%% at CPI 2.0)\n",
            hz / 1e6, 100 * ips * cpi / hz, cpi, 100 * ips / hz, 100 * ips * 2 / hz
    }'
done
echo "CPI: $cpi assumed for this kind of code on a Cortex-M4F at 168 MHz with 5 flash wait states"
echo "behind the ART accelerator (STM32F4): the kernels are float load/multiply/add loops (VLDR 2,"
echo "VMUL/VADD 1, taken branch 2-4 cycles, 14 per VDIV/VSQRT), see docs/FIRMWARE.md."
exit $status

#!/usr/bin/env bash
# make hand-report: host_sim --motion hand on simulated hand sessions and
# re-mount plans (sc_gen, truth known) and on the Ferraris recording: one
# line each with health, RMS and worst |error| / sigma over the 36
# parameters, and the intervals left unmeasured (moving of cycles); the
# consumer sessions and the recording in one pass and in two (--passes 2).
# Usage: hand_report.sh HOST_BIN_DIR OUT_DIR FIXTURE_DIR
set -eu
bin=$1
out=$2
fix=$3
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
line() { # NAME GRADE LOG [PASSES]
    "$bin/host_sim" --grade "$2" --motion hand --passes "${4:-1}" --log "$3" --out "$out/r.json" \
        --no-progress >"$out/r.txt" 2>/dev/null || true
    printf '%-58s %-9s health %-13s %s, moving %s\n' "$1" "$2" \
        "$(grep -o '"health": "[a-z_]*"' "$out/r.json" | cut -d'"' -f4)" \
        "$(awk '$1 == "all" {printf "RMS %s, worst %s", $3, $4}' "$out/r.txt")" \
        "$(grep -o 'moved by a hand[^,]*' "$out/r.txt" | grep -o '[0-9]* of [0-9]*' || echo 0)"
}
for plan in ferraris poses; do
    for seed in 3 4 5; do
        log=$out/$plan-$seed.lcmlog
        "$bin/sc_gen" --plan hand --hand $plan --grade consumer --seed $seed --log "$log" --quiet
        line "sc_gen --plan hand --hand $plan --seed $seed" consumer "$log"
        line "  the same, host_sim --passes 2" consumer "$log" 2
    done
done
for plan in ferraris poses; do
    for seed in 3 4 5; do
        log=$out/$plan-mems-$seed.lcmlog
        "$bin/sc_gen" --plan hand --hand $plan --hand-rest 12 --grade mems --seed $seed --log "$log" --quiet
        line "sc_gen --plan hand --hand $plan --hand-rest 12 --seed $seed" mems "$log"
    done
done
for grade in nav mems; do
    log=$out/remount-$grade.lcmlog
    "$bin/sc_gen" --remount hand --grade $grade --seed 3 --log "$log" --quiet
    line "sc_gen --remount hand --seed 3" $grade "$log"
done
log=$out/ferraris.lcmlog
"$bin/sc_import" "$fix/example_ferraris_session.csv" "$log" --rate 102.4 --gyro gyr_x,gyr_y,gyr_z \
    --gyro-unit deg/s --acc acc_x,acc_y,acc_z --acc-unit m/s^2 2>/dev/null
for p in 1 2; do
    "$bin/host_sim" --grade consumer --motion hand --passes $p --log "$log" --out "$out/f.json" \
        --no-progress --quiet 2>/dev/null || true
    echo "Ferraris recording (consumer, --passes $p): $(grep -o '"health": "[a-z_]*"' "$out/f.json" | cut -d'"' -f4);" \
        "$(bash "$here/compare_peer.sh" "$out/f.json" "$fix/peer_selfcal.tsv" | tail -1 | grep -o '[0-9]* of 21.*')"
done

#!/usr/bin/env bash
# make demo-real: a real recording end to end. The imucal Ferraris session
# (a hand-held 16-bit MEMS, 102.4 Hz, deg/s and m/s^2, no time stamps, no
# temperature; tests/fixtures/imucal-ferraris) -> sc_import -> an LCM log ->
# host_sim --grade mems -> the report on stdout and the result JSON.
# Usage: demo_real.sh HOST_BIN_DIR OUT_DIR FIXTURE_DIR
set -eu
t0=$(date +%s.%N)
bin=$1
out=$2
fix=$3
mkdir -p "$out"
log=$out/ferraris.lcmlog
echo "== sc_import: $fix/example_ferraris_session.csv -> $log"
"$bin/sc_import" "$fix/example_ferraris_session.csv" "$log" --rate 102.4 \
    --gyro gyr_x,gyr_y,gyr_z --gyro-unit deg/s --acc acc_x,acc_y,acc_z --acc-unit m/s^2 \
    --name "imucal Ferraris session (MaD-Lab Erlangen, MIT)" --unit-id 1
echo "== host_sim --grade mems --log $log --out $out/ferraris.json"
"$bin/host_sim" --grade mems --log "$log" --out "$out/ferraris.json" --no-progress \
    >"$out/report.txt" 2>"$out/host_sim.err"
cat "$out/report.txt" "$out/host_sim.err"
echo "== $(grep -o '"samples": [0-9]*, "lost_samples": [0-9]*' "$out/ferraris.json"); \
$(grep -o '"phase": "[a-z_]*", "health": "[a-z_]*"' "$out/ferraris.json")"
echo "   (the rest test allows 0.5 deg/s plus 4 a priori gyro-bias sigmas, 0.56 deg/s for the mems"
echo "   grade; this unit's gyro x bias is about -0.6 deg/s, a consumer part's: without the consumer"
echo "   grade and a front end for hand motion nothing is calibrated yet: issue 14, section 2)"
echo "== result: $out/ferraris.json; the peer's calibration of the same recording:"
echo "   $fix/imucal_peer_calibration.json (in selfcal's names: $fix/README.md)"
echo "== $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN {printf "%.2f", b - a}') s end to end; files in $out"

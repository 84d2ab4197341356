#!/usr/bin/env bash
# make demo-real: a real recording end to end. The imucal Ferraris session
# (a hand-held 16-bit MEMS, 102.4 Hz, deg/s and m/s^2, no time stamps, no
# temperature; tests/fixtures/imucal-ferraris) -> sc_import -> an LCM log ->
# host_sim --grade consumer --motion hand --passes 2 -> the report on stdout, the result
# JSON, and the side-by-side table with imucal's calibration of the same
# recording (tools/import/compare_peer.sh). With FERRARIS_PAGE=FILE the table
# is also written to FILE (make ferraris-page: docs/FERRARIS.md).
# Usage: demo_real.sh HOST_BIN_DIR OUT_DIR FIXTURE_DIR
set -eu
t0=$(date +%s.%N)
bin=$1
out=$2
fix=$3
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
log=$out/ferraris.lcmlog
echo "== sc_import: $fix/example_ferraris_session.csv -> $log"
"$bin/sc_import" "$fix/example_ferraris_session.csv" "$log" --rate 102.4 \
    --gyro gyr_x,gyr_y,gyr_z --gyro-unit deg/s --acc acc_x,acc_y,acc_z --acc-unit m/s^2 \
    --name "imucal Ferraris session (MaD-Lab Erlangen, MIT)" --unit-id 1
echo "== host_sim --grade consumer --motion hand --passes 2 --log $log --out $out/ferraris.json"
"$bin/host_sim" --grade consumer --motion hand --passes 2 --log "$log" --out "$out/ferraris.json" \
    --no-progress >"$out/report.txt" 2>"$out/host_sim.err"
# one pass, for the consistency check below
"$bin/host_sim" --grade consumer --motion hand --log "$log" --out "$out/ferraris-1pass.json" \
    --no-progress --quiet 2>/dev/null || true
cat "$out/report.txt" "$out/host_sim.err"
echo "== selfcal beside imucal's calibration of the same recording ($fix/README.md)"
st=0
bash "$here/compare_peer.sh" "$out/ferraris.json" "$fix/peer_selfcal.tsv" >"$out/peer.md" || st=$?
cat "$out/peer.md"
# the same run started from the peer's calibration (p0 = peer): if the peer
# were right for selfcal's model, the estimates would stay at it
{ echo "grade consumer"; echo "motion hand"
  grep -v '^#' "$fix/peer_selfcal.tsv" | awk 'NF >= 2 {print "p0", $1, $2}'; } >"$out/peer_p0.cfg"
"$bin/host_sim" --config "$out/peer_p0.cfg" --log "$log" --out "$out/ferraris_p0.json" \
    --no-progress --quiet 2>/dev/null || true
bash "$here/compare_peer.sh" "$out/ferraris_p0.json" "$fix/peer_selfcal.tsv" >"$out/peer_p0.md" || true
echo "== started from the peer's calibration (p0 = peer): $(tail -1 "$out/peer_p0.md")"
# a third calibration of the same data, without a filter (tools/import/rest_fit.c:
# batch least squares on |f| at the rests and the rest-to-rest links)
fcsv=$fix/example_ferraris_session.csv
"$bin/rest_fit" "$fcsv" 102.4 >"$out/rest_fit.tsv"
bash "$here/compare_peer.sh" "$out/ferraris.json" "$out/rest_fit.tsv" rest_fit >"$out/selfcal_vs_fit.md" || true
bash "$here/compare_peer.sh" "$out/rest_fit.tsv" "$fix/peer_selfcal.tsv" >"$out/fit_vs_peer.md" || true
# each calibration's own consistency on the recording, no filter involved
"$bin/rest_fit" "$fcsv" 102.4 --check none=none --check imucal="$fix/peer_selfcal.tsv" \
    --check selfcal="$out/ferraris.json" --check selfcal1="$out/ferraris-1pass.json" \
    --check rest_fit="$out/rest_fit.tsv" >"$out/consistency.txt"
# which of the peer's accelerometer values the links reject: its nine held (at
# its own gravity, imucal's 9.81), the gyro fitted; then three of them freed
{
    for free in "" acc.gamma.yx,acc.gamma.zx,acc.gamma.zy acc.gamma.xx,acc.gamma.yy,acc.gamma.zz \
                acc.bias.x,acc.bias.y,acc.bias.z; do
        "$bin/rest_fit" "$fcsv" 102.4 --gravity 9.81 --hold-acc "$fix/peer_selfcal.tsv" \
            ${free:+--free $free} | awk -v f="${free:-none}" '
            /^# links RMS/ {l = $4}
            /spread \(std\)/ {for (i = 1; i <= NF; i++) if ($i == "(std)") s = $(i + 1)}
            END {printf "peer'"'"'s accelerometer held, freed: %-44s links RMS %s deg, |f| spread %s mg\n", f, l, s}'
    done
    "$bin/rest_fit" "$fcsv" 102.4 --gravity 9.81 | awk '
        /^# links RMS/ {l = $4}
        /spread \(std\)/ {for (i = 1; i <= NF; i++) if ($i == "(std)") s = $(i + 1)}
        END {printf "all 21 fitted:                                                 links RMS %s deg, |f| spread %s mg\n", l, s}'
} >"$out/held.txt"
echo "== rest to rest: gyro-predicted vs measured gravity; |f| at the rests (rest_fit --check):"
sed 's/^/   /' "$out/consistency.txt"
echo "== rest_fit (a batch fit of the same checks, no filter): selfcal beside it: $(tail -1 "$out/selfcal_vs_fit.md"); it beside the peer: $(tail -1 "$out/fit_vs_peer.md")"
sed 's/^/   /' "$out/held.txt"
# the same kind of session simulated, where the truth is known (sc_gen's
# Ferraris-like hand plan, consumer grade): how far selfcal's estimates of
# the two accelerometer misalignments are from it, in its own sigmas
sim=$out/sim-ferraris.lcmlog
"$bin/sc_gen" --plan hand --hand ferraris --grade consumer --seed 3 --log "$sim" --quiet
"$bin/host_sim" --grade consumer --motion hand --passes 2 --log "$sim" --out "$out/sim-ferraris.json" \
    --no-progress >"$out/sim-report.txt" 2>/dev/null || true
grep -E '^  (acc\.gamma\.(yx|zy)|gyro\.theta\.xy|all) ' "$out/sim-report.txt" >"$out/sim-lines.txt" || true
echo "== simulated Ferraris-like session, truth known (sc_gen --plan hand --hand ferraris --seed 3):"
sed 's/^/   /' "$out/sim-lines.txt"
if [ -n "${FERRARIS_PAGE:-}" ]; then
    {
        echo "# The Ferraris recording: selfcal beside imucal"
        echo
        echo "Generated by \`make ferraris-page\` (tools/import/demo_real.sh); do not edit."
        echo "The recording, the peer's calibration and its mapping to selfcal's names:"
        echo "[tests/fixtures/imucal-ferraris/README.md](../tests/fixtures/imucal-ferraris/README.md)."
        echo "selfcal: \`sc_import\` (102.4 Hz, deg/s, m/s^2) -> \`host_sim --grade consumer"
        echo "--motion hand --passes 2\`, no section list. The combined sigma is"
        echo "sqrt(sigma_selfcal^2 + u_peer^2) with the peer's uncertainty of issue 14"
        echo "(5 mg, 0.3 %, 0.02 deg/s, 0.5 %). SI units."
        echo
        grep -E 'filter health|measurements used|moved by a hand' "$out/report.txt" | sed 's/^ */    /'
        echo
        cat "$out/peer.md"
        echo
        echo "## Started from the peer's calibration"
        echo
        echo "The same run with the peer's values as the a priori values (\`p0\`, the"
        echo "library compensates with them from the first sample): where selfcal's model"
        echo "and the data agree with the peer, the estimates stay at it."
        echo
        cat "$out/peer_p0.md"
        echo
        echo "## Each calibration's consistency on the recording"
        echo
        echo "No filter: \`rest_fit --check\` (tools/import/rest_fit.c) finds the rests (0.1 s blocks,"
        echo "rate below 8.5 deg/s, f steady within 0.1 m/s^2, at least 1.5 s) and applies a"
        echo "calibration to both sensors. Two checks. Rest to rest: it integrates the gyro"
        echo "rates from the middle of one rest to the middle of the next and compares the"
        echo "gravity direction they predict with the one the accelerometers measure there"
        echo "(the noise densities measured at rest, MODEL.md 13, predict about 0.03 deg over"
        echo "these 5 to 15 s). |f|: the accelerometers alone, every rest sees the same"
        echo "gravity, so the calibrated |f| should be the same at every rest (noise: well"
        echo "under 0.1 mg for rests of seconds). \`selfcal\` is the two-pass result above,"
        echo "\`selfcal1\` one pass, \`rest_fit\` the batch fit below."
        echo
        echo '```'
        cat "$out/consistency.txt"
        echo '```'
        echo
        echo "## A third calibration: the same checks fitted, no filter"
        echo
        echo "\`rest_fit\` (tools/import/rest_fit.c, \`make host\`) fits the 21 parameters to"
        echo "the two checks above by Gauss-Newton: |f| against gravity at every rest"
        echo "(weight 0.1 mg) and the gravity direction carried by the gyros between"
        echo "consecutive rests (weight 0.1 deg), with selfcal's consumer prior. No filter,"
        echo "no section list, no motion model: what the rests and links alone say. Its"
        echo "sigmas are scaled by the root of its reduced chi-square (the links leave about"
        echo "0.2 deg where the noise predicts 0.03). selfcal beside it:"
        echo
        cat "$out/selfcal_vs_fit.md"
        echo
        echo "It beside the peer:"
        echo
        cat "$out/fit_vs_peer.md"
        echo
        echo "Which of the peer's accelerometer values the links reject: the peer's nine"
        echo "held (at its own gravity, imucal's 9.81 m/s^2) and the best gyro calibration"
        echo "fitted, then three of the nine freed as well:"
        echo
        echo '```'
        cat "$out/held.txt"
        echo '```'
        echo
        echo "A simulated session of the same kind, where the truth is known (\`sc_gen"
        echo "--plan hand --hand ferraris --grade consumer --seed 3\`, then \`host_sim --grade"
        echo "consumer --motion hand --passes 2\`): selfcal's errors on the two misalignments"
        echo "the peer disagrees with, and on the gyro term they are coupled with, in selfcal's"
        echo "own sigmas (columns: estimate, sigma, sigma0, truth, error, error/sigma; the last"
        echo "line: all 36 parameters, RMS and worst error/sigma):"
        echo
        echo '```'
        cat "$out/sim-lines.txt"
        echo '```'
        echo
        echo "## What the checks say"
        echo
        echo "Three calibrations of one recording: imucal's (from the six faces, which it"
        echo "takes to be exactly square to each other, and the three turns, which it takes"
        echo "to be exactly 360 deg), selfcal's (a filter, no segments) and rest_fit's (the"
        echo "rests and links fitted in one batch). On the accelerometers' scale factors and"
        echo "biases all three agree, and selfcal's |f| spread over the rests is close to"
        echo "the peer's: the second pass uses the magnitude at the faces held once, which"
        echo "one pass defers (MODEL-NOTES \"Large initial errors\"). selfcal and rest_fit"
        echo "agree on every parameter. The peer and selfcal differ on acc.gamma.yx and"
        echo "acc.gamma.zy by about 3 combined sigmas. The rests are all faces, where |f|"
        echo "hardly sees a misalignment; the misalignments are decided by the gravity"
        echo "direction the gyros carry from one face to the next. Held at the peer's"
        echo "accelerometer values, no gyro calibration brings those links down to where"
        echo "the all-free fit has them; freeing the peer's three misalignments alone does,"
        echo "freeing its scale factors or its biases does not. The links reject the peer's"
        echo "misalignments, which its method takes from the squareness of faces a hand"
        echo "held: on these two the evidence is against the peer's 0.3 % uncertainty, not"
        echo "against selfcal."
    } >"$FERRARIS_PAGE"
    echo "== wrote $FERRARIS_PAGE"
fi
if [ $st -eq 0 ]; then
    echo "== acceptance (issue 14): met"
else
    echo "== acceptance (issue 14): not met: $(tail -1 "$out/peer.md"); outside:$(grep -o '^| [a-z_.]* |[^*]*\*\*out' "$out/peer.md" | awk '{printf " %s", $2}') (rest_fit above: the evidence on those)"
fi
echo "== $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN {printf "%.2f", b - a}') s end to end; files in $out"

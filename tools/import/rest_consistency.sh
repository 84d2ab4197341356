#!/usr/bin/env bash
# rest_consistency.sh CSV RATE_HZ CALIB... : a calibration's consistency on a
# recording, without a filter. Every rest (0.1 s blocks: rate below 8.5
# deg/s, each block's mean specific force within 0.1 m/s^2 of its run's
# first, at least 1.5 s) gives the calibrated gravity direction; the
# calibrated gyro rates, integrated from the middle of one rest to the
# middle of the next, rotate it into the next: the angle between that
# prediction and the measured direction is the calibration's disagreement
# over the motion between them. CSV columns gyr_x gyr_y gyr_z (deg/s) and
# acc_x acc_y acc_z (m/s^2) by name. Each CALIB is NAME=FILE, FILE either
# host_sim's result JSON or a TSV "name value" in selfcal's names (SI);
# NAME=none applies nothing. Prints two lines per calibration: RMS, max and
# each motion's angle in degrees; and the spread of the calibrated |f| over
# the rests (the accelerometers alone: every rest sees the same gravity).
# RC_RESTS=1 in the environment also lists the rests.
set -eu
csv=$1
rate=$2
shift 2
for spec in "$@"; do
    name=${spec%%=*}
    file=${spec#*=}
    if [ "$file" = none ]; then
        cal=""
    elif grep -q '"parameters"' "$file"; then
        cal=$(sed -n 's/.*"name": "\([a-z_.]*\)", "unit": "[^"]*", "estimate": \([-0-9.e+]*\).*/\1 \2/p' "$file")
    else
        cal=$(grep -v '^#' "$file" | awk 'NF >= 2 {print $1, $2}')
    fi
    printf '%s\n' "$cal" | awk -v name="$name" -v rate="$rate" -F, '
    function inv3(M, I,   d) {
        d = M[1]*(M[5]*M[9]-M[6]*M[8]) - M[2]*(M[4]*M[9]-M[6]*M[7]) + M[3]*(M[4]*M[8]-M[5]*M[7])
        I[1] = (M[5]*M[9]-M[6]*M[8])/d; I[2] = (M[3]*M[8]-M[2]*M[9])/d; I[3] = (M[2]*M[6]-M[3]*M[5])/d
        I[4] = (M[6]*M[7]-M[4]*M[9])/d; I[5] = (M[1]*M[9]-M[3]*M[7])/d; I[6] = (M[3]*M[4]-M[1]*M[6])/d
        I[7] = (M[4]*M[8]-M[5]*M[7])/d; I[8] = (M[2]*M[7]-M[1]*M[8])/d; I[9] = (M[1]*M[5]-M[2]*M[4])/d
    }
    function v(k) { return (k in P) ? P[k] : 0 }
    FILENAME == "-" { split($0, a, " "); if (a[1] != "") P[a[1]] = a[2] + 0; next }
    FNR == 1 { for (i = 1; i <= NF; i++) col[$i] = i
        G[1] = 1 + v("acc.gamma.xx"); G[2] = 0; G[3] = 0
        G[4] = v("acc.gamma.yx"); G[5] = 1 + v("acc.gamma.yy"); G[6] = 0
        G[7] = v("acc.gamma.zx"); G[8] = v("acc.gamma.zy"); G[9] = 1 + v("acc.gamma.zz")
        split("xx xy xz yx yy yz zx zy zz", th, " ")
        for (i = 1; i <= 9; i++) T[i] = v("gyro.theta." th[i]) + (i == 1 || i == 5 || i == 9)
        inv3(G, Gi); inv3(T, Ti)
        split("x y z", ax, " ")
        for (i = 1; i <= 3; i++) { ba[i] = v("acc.bias." ax[i]); bg[i] = v("gyro.bias." ax[i]) }
        next }
    {   n++
        for (i = 1; i <= 3; i++) {
            rw[i] = $(col["gyr_" ax[i]]) * 3.14159265358979 / 180 - bg[i]
            rf[i] = $(col["acc_" ax[i]]) - ba[i]
        }
        for (i = 1; i <= 3; i++) {
            W[n, i] = Ti[3*i-2]*rw[1] + Ti[3*i-1]*rw[2] + Ti[3*i]*rw[3]
            F[n, i] = Gi[3*i-2]*rf[1] + Gi[3*i-1]*rf[2] + Gi[3*i]*rf[3]
        }
    }
    END {
        B = 10; nr = 0; run = 0
        for (s = 1; s + B - 1 <= n; s += B) {
            for (i = 1; i <= 3; i++) { w[i] = 0; f[i] = 0
                for (j = s; j < s + B; j++) { w[i] += W[j, i] / B; f[i] += F[j, i] / B } }
            still = sqrt(w[1]^2 + w[2]^2 + w[3]^2) < 8.5 * 3.14159265358979 / 180
            if (still && run > 0) still = sqrt((f[1]-r0[1])^2 + (f[2]-r0[2])^2 + (f[3]-r0[3])^2) < 0.1
            if (still) { if (run == 0) { st = s; for (i = 1; i <= 3; i++) r0[i] = f[i] }; run++ }
            else {
                if (run >= 15) { nr++; R0[nr] = st; R1[nr] = st + run * B }
                run = 0
                if (sqrt(w[1]^2 + w[2]^2 + w[3]^2) < 8.5 * 3.14159265358979 / 180) {
                    run = 1; st = s; for (i = 1; i <= 3; i++) r0[i] = f[i] }
            }
        }
        if (run >= 15) { nr++; R0[nr] = st; R1[nr] = st + run * B }
        dt = 1 / rate; ss = 0; mx = 0; out = ""
        for (k = 1; k < nr; k++) {
            for (i = 1; i <= 3; i++) { fa[i] = 0; fb[i] = 0
                for (j = R0[k]; j < R1[k]; j++) fa[i] += F[j, i] / (R1[k] - R0[k])
                for (j = R0[k+1]; j < R1[k+1]; j++) fb[i] += F[j, i] / (R1[k+1] - R0[k+1]) }
            q0 = 1; q1 = 0; q2 = 0; q3 = 0
            for (j = int((R0[k] + R1[k]) / 2); j < int((R0[k+1] + R1[k+1]) / 2); j++) {
                t1 = W[j, 1] * dt; t2 = W[j, 2] * dt; t3 = W[j, 3] * dt
                an = sqrt(t1^2 + t2^2 + t3^2); c = cos(an / 2); sn = an > 1e-12 ? sin(an / 2) / an : 0.5
                p0 = c; p1 = sn * t1; p2 = sn * t2; p3 = sn * t3
                n0 = q0*p0 - q1*p1 - q2*p2 - q3*p3; n1 = q0*p1 + q1*p0 + q2*p3 - q3*p2
                n2 = q0*p2 - q1*p3 + q2*p0 + q3*p1; n3 = q0*p3 + q1*p2 - q2*p1 + q3*p0
                q0 = n0; q1 = n1; q2 = n2; q3 = n3
            }
            # q maps the next rest'"'"'s axes to this one'"'"'s: f_next = C(q)^T f_this
            C[1] = q0^2+q1^2-q2^2-q3^2; C[2] = 2*(q1*q2-q0*q3); C[3] = 2*(q1*q3+q0*q2)
            C[4] = 2*(q1*q2+q0*q3); C[5] = q0^2-q1^2+q2^2-q3^2; C[6] = 2*(q2*q3-q0*q1)
            C[7] = 2*(q1*q3-q0*q2); C[8] = 2*(q2*q3+q0*q1); C[9] = q0^2-q1^2-q2^2+q3^2
            for (i = 1; i <= 3; i++) pr[i] = C[i]*fa[1] + C[3+i]*fa[2] + C[6+i]*fa[3]
            cs = (pr[1]*fb[1] + pr[2]*fb[2] + pr[3]*fb[3]) / sqrt((pr[1]^2+pr[2]^2+pr[3]^2) * (fb[1]^2+fb[2]^2+fb[3]^2))
            if (cs > 1) cs = 1
            d = atan2(sqrt(1 - cs * cs), cs) * 180 / 3.14159265358979
            ss += d * d; if (d > mx) mx = d; out = out sprintf(" %.2f", d)
        }
        printf "%-8s %d motions between %d rests: RMS %.3f deg, max %.3f deg; each:%s\n", name, nr - 1, nr, sqrt(ss / (nr - 1)), mx, out
        # the accelerometers alone: |f| is the same gravity at every rest
        sm = 0; sq = 0; out = ""
        for (k = 1; k <= nr; k++) {
            for (i = 1; i <= 3; i++) { fa[i] = 0
                for (j = R0[k]; j < R1[k]; j++) fa[i] += F[j, i] / (R1[k] - R0[k]) }
            g[k] = sqrt(fa[1]^2 + fa[2]^2 + fa[3]^2); sm += g[k]
            if (ENVIRON["RC_RESTS"] != "") printf "rest %d: t %.1f..%.1f s, f %.3f %.3f %.3f\n", k, (R0[k] - 1) / rate, (R1[k] - 1) / rate, fa[1], fa[2], fa[3] }
        sm /= nr
        for (k = 1; k <= nr; k++) { sq += (g[k] - sm)^2; out = out sprintf(" %+.2f", (g[k] - sm) / 9.80665e-3) }
        printf "%-8s |f| at the %d rests: mean %.5f m/s^2, spread (std) %.3f mg; each, mg from the mean:%s\n", name, nr, sm, sqrt(sq / nr) / 9.80665e-3, out
    }' - "$csv"
done

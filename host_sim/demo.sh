#!/usr/bin/env bash
# demo.sh - the demo: host_sim listening on LCM (UDP multicast on loopback,
# ttl=0), the generator live (nav grade, self-heating), then the report and
# a PNG plot of the sigmas of the temperature coefficients over time.
#
# Usage: host_sim/demo.sh BUILD_HOST_DIR OUT_DIR
# Environment: DEMO_NETNS=auto|yes|no  (auto: this network if its multicast
#   group is routable, else a private network namespace, as root)
#   DEMO_SPEED=X  real-time multiple of the generator (default: its own, 60)
#   DEMO_URL=URL  LCM URL (default udpm://239.255.76.67:7667?ttl=0)
#   DEMO_LIMIT=S  bound of the generator's run (default 900 s); host_sim is
#                 bounded by its --timeout 30 plus 30 s; past a bound the
#                 process is killed and the demo fails with a message
set -u
bin=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=../scripts/lcm_tools.sh
. "$here/../scripts/lcm_tools.sh"
url=${DEMO_URL:-udpm://239.255.76.67:7667?ttl=0}
group=$(printf '%s' "$url" | sed -n 's|^udpm://\([0-9.]*\).*|\1|p')
mode=${DEMO_NETNS:-auto}

routable() {
    [ -n "$group" ] && ip route get "$group" >/dev/null 2>&1
}

if [ "${DEMO_IN_NETNS:-0}" = 1 ]; then
    # inside the private namespace: loopback up, multicast routed over it
    ip link set lo up && ip link set lo multicast on &&
        ip route add 224.0.0.0/4 dev lo || { echo "demo: cannot set up loopback multicast" >&2; exit 1; }
elif [ "$mode" = yes ] || { [ "$mode" = auto ] && ! routable; }; then
    if [ "$mode" = auto ]; then
        echo "demo: no route for multicast group $group here: running in a private network namespace" >&2
    fi
    if [ "$(id -u)" != 0 ] || ! unshare -n true 2>/dev/null; then
        echo "demo: UDP multicast needs a route, and a private network namespace needs root." >&2
        echo "      As root, add the route on loopback and rerun make demo:" >&2
        echo "        ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo" >&2
        exit 1
    fi
    DEMO_IN_NETNS=1 exec unshare -n bash "$0" "$@"
fi

mkdir -p "$out"
rm -f "$out/ready" "$out/result.json" "$out/trace.csv" "$out/report.txt" "$out/tc_sigmas.png"
echo "demo: host_sim listening on $url" >&2
"$bin/host_sim" --lcm "$url" --grade nav --out "$out/result.json" --trace "$out/trace.csv" \
    --ready-file "$out/ready" --timeout 30 >"$out/report.txt" &
hs=$!
for _ in $(seq 100); do
    [ -f "$out/ready" ] && break
    kill -0 "$hs" 2>/dev/null || break
    sleep 0.05
done
if [ ! -f "$out/ready" ]; then
    echo "demo: host_sim did not start" >&2
    stop_helper "$hs" 2
    exit 1
fi
speed=()
[ -n "${DEMO_SPEED:-}" ] && speed=(--speed "$DEMO_SPEED")
echo "demo: generator live: nav grade, self-heating, three-cycle plan (about 37 minutes of data)" >&2
timeout -s KILL "${DEMO_LIMIT:-900}" \
    "$bin/sc_gen" --lcm "$url" --grade nav --profile self-heating --plan three-cycles "${speed[@]}"
gen_rc=$?
[ "$gen_rc" = 137 ] && echo "demo: the generator ran past ${DEMO_LIMIT:-900} s: killed" >&2
bounded_wait "$hs" 60 "demo: host_sim"
hs_rc=$?
cat "$out/report.txt"
if [ "$gen_rc" != 0 ] || [ "$hs_rc" != 0 ]; then
    echo "demo: failed (generator $gen_rc, host_sim $hs_rc)" >&2
    exit 1
fi
# messages lost on the way (seq gaps of the samples; the library counts them too)
sum_key() {
    sed -n "s/.*\"$1\": \([0-9]*\).*/\1/p" "$out/result.json" | awk '{s += $1} END {print s + 0}'
}
lost=$(sum_key lost_samples)
tlost=$(sum_key temperature_lost)
echo "demo: messages lost in transit: IMU samples ${lost:-?}, temperature readings ${tlost:-?}"
if gnuplot -e "trace='$out/trace.csv'; out='$out/tc_sigmas.png'; unit=1" \
    "$here/plot_tc_sigmas.gp"; then
    echo "demo: plot of the temperature coefficients' sigmas: $out/tc_sigmas.png"
else
    echo "demo: gnuplot failed; the trace is $out/trace.csv" >&2
    exit 1
fi
echo "demo: result $out/result.json, trace $out/trace.csv, report $out/report.txt"

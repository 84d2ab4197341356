#!/usr/bin/env bash
# netns_run.sh - generator and host_sim as separate processes over UDP
# multicast, inside private network namespaces (run under `unshare -n`, as
# root; nothing outside the namespaces is touched).
#
#   netns_run.sh loopback BIN OUT [sc_gen args...]
#       one namespace: loopback up, multicast routed over it, ttl=0
#   netns_run.sh veth TTL BIN OUT [sc_gen args...]
#       two namespaces joined by a veth pair, as a turntable PC and a
#       calibration PC: the generator here, host_sim in the other, ttl=TTL
#
# host_sim writes OUT/live.json and its report OUT/report.txt; the
# generator's summary goes to OUT/gen.txt. In loopback mode lcm-logger
# (when installed) records everything on the network to OUT/recorded.lcmlog,
# host_sim's SELFCAL_ESTIMATE included. Exit status: non-zero if a process
# failed or host_sim did not start.
set -u
mode=$1
shift
ttl=0
if [ "$mode" = veth ]; then
    ttl=$1
    shift
fi
bin=$1
out=$2
shift 2
url="udpm://239.255.76.67:7667?ttl=$ttl"
peer=""
run_hs=()

fail() {
    echo "netns_run: $*" >&2
    [ -n "$peer" ] && kill "$peer" 2>/dev/null
    exit 1
}

ip link set lo up || fail "cannot bring loopback up (root needed)"
if [ "$mode" = loopback ]; then
    ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo ||
        fail "cannot route multicast over loopback"
else
    # the calibration PC: a second namespace, held open by a sleeping process
    unshare -n sleep 120 &
    peer=$!
    for _ in $(seq 50); do
        [ "$(readlink /proc/$peer/ns/net)" != "$(readlink /proc/self/ns/net)" ] && break
        sleep 0.02
    done
    ns="--net=/proc/$peer/ns/net"
    ip link add sc_tt type veth peer name sc_cal netns "$peer" || fail "cannot create a veth pair"
    ip addr add 10.213.0.1/24 dev sc_tt && ip link set sc_tt up &&
        ip route add 224.0.0.0/4 dev sc_tt || fail "cannot configure this end"
    nsenter "$ns" sh -c 'ip link set lo up && ip addr add 10.213.0.2/24 dev sc_cal &&
        ip link set sc_cal up && ip route add 224.0.0.0/4 dev sc_cal' ||
        fail "cannot configure the other end"
    run_hs=(nsenter "$ns")
fi

rm -f "$out/ready" "$out/live.json"
"${run_hs[@]}" "$bin/host_sim" --lcm "$url" --out "$out/live.json" --ready-file "$out/ready" \
    --timeout "${HOST_TIMEOUT:-20}" >"$out/report.txt" 2>"$out/host.txt" &
hs=$!
for _ in $(seq 200); do
    [ -f "$out/ready" ] && break
    kill -0 "$hs" 2>/dev/null || break
    sleep 0.02
done
[ -f "$out/ready" ] || fail "host_sim did not start: $(cat "$out/host.txt")"
logger=""
rm -f "$out/recorded.lcmlog"
if [ "$mode" = loopback ] && command -v lcm-logger >/dev/null; then
    lcm-logger -q -f --lcm-url="$url&recv_buf_size=4194304" "$out/recorded.lcmlog" \
        >"$out/logger.txt" 2>&1 &
    logger=$!
    sleep 0.5 # lcm-logger has no ready signal
fi
"$bin/sc_gen" --lcm "$url" "$@" 2>"$out/gen.txt"
gen_rc=$?
wait "$hs"
hs_rc=$?
if [ -n "$logger" ]; then
    sleep 0.2
    kill -INT "$logger" 2>/dev/null
    wait "$logger"
fi
[ -n "$peer" ] && kill "$peer" 2>/dev/null
[ "$gen_rc" = 0 ] || fail "sc_gen failed ($gen_rc): $(cat "$out/gen.txt")"
[ "$hs_rc" = 0 ] || fail "host_sim failed ($hs_rc): $(cat "$out/host.txt")"
exit 0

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
# failed or host_sim did not start; 77 if a requested qdisc is unavailable.
#
# Faults (loopback mode; lcm-logger is then not run):
#   TC_QDISC="netem loss 2%"   tc qdisc add dev lo root $TC_QDISC (any qdisc:
#                              "tbf rate 10mbit burst 4kb limit 8kb" too)
#   HOST_URL_OPTS="&recv_buf_size=65536"   appended to host_sim's URL
#   HOST_STOP_AT=S HOST_STOP_FOR=S   SIGSTOP host_sim S s after the generator
#                              started, SIGCONT it S s later
#   HOST_ARGS="..."            more host_sim options (word-split)
#   HOST_KILL_AT=S             SIGKILL host_sim S s after the generator started
#                              and start it again at once with --resume
#                              (with HOST_ARGS="--checkpoint DIR ...")
# OUT/net.txt then holds the kernel's view: the qdisc's statistics and the
# UDP counters of /proc/net/snmp (RcvbufErrors: datagrams dropped because a
# socket's receive buffer was full).
#
# Bounds (issue 13): lcm-logger is the one of the LCM built against
# (scripts/lcm_tools.sh: never a Python wrapper first on PATH, which
# ignores SIGINT in the background); helpers are stopped with SIGTERM, then
# SIGKILL; every wait is bounded (NETNS_LIMIT s for the generator, default
# 600; host_sim its --timeout plus NETNS_GRACE, default 30); a process past
# its bound is killed and the run fails with a message (exit status 124).
set -u
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=../../scripts/lcm_tools.sh
. "$here/../../scripts/lcm_tools.sh"
limit=${NETNS_LIMIT:-600}
grace=${NETNS_GRACE:-30}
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

cleanup() {
    local p
    for p in ${gen:-} ${hs:-} ${logger:-} ${stopper:-} $peer; do
        stop_helper "$p" 1
    done
}

fail() {
    echo "netns_run: $*" >&2
    cleanup
    exit "${fail_status:-1}"
}

faults=""
[ -n "${TC_QDISC:-}${HOST_URL_OPTS:-}${HOST_STOP_AT:-}${HOST_KILL_AT:-}" ] && faults=1
ip link set lo up || fail "cannot bring loopback up (root needed)"
if [ "$mode" = loopback ]; then
    ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo ||
        fail "cannot route multicast over loopback"
    if [ -n "${TC_QDISC:-}" ]; then
        # shellcheck disable=SC2086
        if ! tc qdisc add dev lo root ${TC_QDISC} 2>"$out/tc.txt"; then
            echo "netns_run: tc qdisc add dev lo root ${TC_QDISC}: $(cat "$out/tc.txt")" >&2
            exit 77
        fi
    fi
else
    # the calibration PC: a second namespace, held open by a sleeping process
    unshare -n sleep "$((limit + grace + 60))" &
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

# shellcheck disable=SC2206
hs_extra=(${HOST_ARGS:-})
start_hs() {
    rm -f "$out/ready"
    "${run_hs[@]}" "$bin/host_sim" --lcm "$url${HOST_URL_OPTS:-}" --out "$out/live.json" \
        --ready-file "$out/ready" --timeout "${HOST_TIMEOUT:-20}" "${hs_extra[@]}" "$@" \
        >"$out/report.txt" 2>>"$out/host.txt" &
    hs=$!
    for _ in $(seq 200); do
        [ -f "$out/ready" ] && break
        kill -0 "$hs" 2>/dev/null || break
        sleep 0.02
    done
    [ -f "$out/ready" ] || fail "host_sim did not start: $(cat "$out/host.txt")"
}
rm -f "$out/live.json" "$out/host.txt"
start_hs
logger=""
rm -f "$out/recorded.lcmlog"
logger_bin=$(lcm_tool lcm-logger)
if [ "$mode" = loopback ] && [ -z "$faults" ] && [ -n "$logger_bin" ]; then
    "$logger_bin" -q -f --lcm-url="$url&recv_buf_size=4194304" "$out/recorded.lcmlog" \
        >"$out/logger.txt" 2>&1 &
    logger=$!
    sleep 0.5 # lcm-logger has no ready signal
fi
stopper=""
if [ -n "${HOST_STOP_AT:-}" ]; then
    (sleep "$HOST_STOP_AT" && kill -STOP "$hs" && sleep "${HOST_STOP_FOR:-2}" &&
        kill -CONT "$hs") &
    stopper=$!
fi
"$bin/sc_gen" --lcm "$url" "$@" 2>"$out/gen.txt" &
gen=$!
if [ -n "${HOST_KILL_AT:-}" ]; then
    sleep "$HOST_KILL_AT"
    kill -KILL "$hs"
    wait "$hs" 2>/dev/null # SIGKILL: bounded
    echo "netns_run: host_sim SIGKILLed, restarting it with --resume" >>"$out/host.txt"
    start_hs --resume
fi
fail_status=124
bounded_wait "$gen" "$limit" "netns_run: sc_gen"
gen_rc=$?
[ "$gen_rc" = 124 ] && fail "sc_gen ran past $limit s (NETNS_LIMIT)"
gen=""
if [ -n "$stopper" ]; then
    bounded_wait "$stopper" "$((${HOST_STOP_FOR:-2} + 10))" "netns_run: the SIGSTOP helper"
    stopper=""
    kill -CONT "$hs" 2>/dev/null # never leave it stopped
fi
bounded_wait "$hs" "$((${HOST_TIMEOUT:-20} + grace))" "netns_run: host_sim"
hs_rc=$?
[ "$hs_rc" = 124 ] && fail "host_sim ran past its --timeout + $grace s"
hs=""
fail_status=1
if [ -n "$logger" ]; then
    sleep 0.2
    # SIGTERM (lcm-logger flushes and exits on it), SIGKILL 5 s later
    stop_helper "$logger" 5 || echo "netns_run: lcm-logger ignored SIGTERM: killed" >&2
    logger=""
fi
if [ -n "$faults" ]; then
    { tc -s qdisc show dev lo; grep '^Udp:' /proc/net/snmp; } >"$out/net.txt" 2>&1
fi
[ -n "$peer" ] && stop_helper "$peer" 1
peer=""
[ "$gen_rc" = 0 ] || fail "sc_gen failed ($gen_rc): $(cat "$out/gen.txt")"
[ "$hs_rc" = 0 ] || fail "host_sim failed ($hs_rc): $(cat "$out/host.txt")"
exit 0

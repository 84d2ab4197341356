# scripts/lcm_tools.sh - sourced by the test and demo scripts (bash).
#
# The LCM tools of the LCM the project is built against, never whatever is
# first on PATH: where LCM's Python package is installed (pip install lcm),
# `lcm-logger` on PATH is a Python wrapper, which, started in the background
# of a non-interactive shell, ignores SIGINT - a test waiting on it never
# ends (issue 13). And helpers stopped with signals they cannot ignore,
# every wait bounded.
#
#   lcm_tool NAME          path of the tool (lcm-logger, lcm-logplayer, lcm-gen),
#                          from $LCM_BIN_DIR if set (a source build), else from
#                          the Debian package liblcm-bin (dpkg -L), else
#                          /usr/bin or /usr/local/bin; an ELF executable only.
#                          Prints nothing and fails if there is none.
#   stop_helper PID [S]    SIGTERM, then SIGKILL after S s (default 2); reaps it.
#                          Returns 0 if it ended on SIGTERM, 1 if it had to be
#                          killed.
#   bounded_wait PID S WHAT   wait for PID at most S s; past that SIGKILL it,
#                          print "WHAT: still running after S s: killed" on
#                          stderr and return 124; else PID's exit status.

_lcm_is_elf() {
    [ -f "$1" ] && [ -x "$1" ] && [ "$(head -c 4 "$1" 2>/dev/null | od -An -c | tr -d ' ')" = '177ELF' ]
}

lcm_tool() {
    local name=$1 p
    if [ -n "${LCM_BIN_DIR:-}" ]; then
        _lcm_is_elf "$LCM_BIN_DIR/$name" && { printf '%s\n' "$LCM_BIN_DIR/$name"; return 0; }
        return 1
    fi
    if command -v dpkg >/dev/null 2>&1; then
        p=$(dpkg -L liblcm-bin 2>/dev/null | grep -m1 "/bin/$name\$")
        [ -n "$p" ] && _lcm_is_elf "$p" && { printf '%s\n' "$p"; return 0; }
    fi
    for p in /usr/bin/$name /usr/local/bin/$name; do
        _lcm_is_elf "$p" && { printf '%s\n' "$p"; return 0; }
    done
    return 1
}

# true while PID runs: not gone, and not a zombie (a child of ours that
# exited stays one until waited for; kill -0 still succeeds on it)
_alive() {
    local st
    kill -0 "$1" 2>/dev/null || return 1
    st=$(sed -n 's/^.*) \([A-Za-z]\).*/\1/p' "/proc/$1/stat" 2>/dev/null)
    [ "$st" != Z ]
}

stop_helper() {
    local pid=$1 grace=${2:-2} i n
    _alive "$pid" || { wait "$pid" 2>/dev/null; return 0; }
    kill -TERM "$pid" 2>/dev/null
    n=$(awk -v g="$grace" 'BEGIN {print int(g * 20)}')
    for ((i = 0; i < n; i++)); do
        _alive "$pid" || break
        sleep 0.05
    done
    if _alive "$pid"; then
        kill -KILL "$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
        return 1
    fi
    wait "$pid" 2>/dev/null
    return 0
}

bounded_wait() {
    local pid=$1 limit=$2 what=$3 i n
    n=$(awk -v g="$limit" 'BEGIN {print int(g * 10)}')
    for ((i = 0; i < n; i++)); do
        if ! _alive "$pid"; then
            wait "$pid"
            return $?
        fi
        sleep 0.1
    done
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    echo "$what: still running after $limit s: killed" >&2
    return 124
}

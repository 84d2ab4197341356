#!/usr/bin/env bash
# Runs CMocka suites, shows their output, and ends with one line
# "N passed, N failed" over all of them. CMocka 1.1.5 prints its summary on
# stderr, so both streams are captured. A suite that crashes or prints no
# summary counts as one failure; one whose tests all skipped (e.g. the
# network-namespace suites without root) does not, and the skips are listed.
# Each suite runs under timeout(1) (SUITE_TIMEOUT s, default 1800; its whole
# process group is killed past it): a hang is a failure with a message,
# never a `make test` without end (issue 13).
# Usage: scripts/run_tests.sh SUITE...
set -u
limit=${SUITE_TIMEOUT:-1800}
pass=0
fail=0
skipped=0
for t in "$@"; do
    out=$(timeout -s KILL "$limit" "$t" 2>&1)
    rc=$?
    printf '%s\n' "$out"
    if [ "$rc" -eq 137 ]; then
        echo "suite $(basename "$t") ran past $limit s (SUITE_TIMEOUT) and was killed" >&2
    fi
    p=$(printf '%s\n' "$out" | sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' | tail -1)
    f=$(printf '%s\n' "$out" | sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' | tail -1)
    k=$(printf '%s\n' "$out" | sed -n 's/^\[  SKIPPED \] \([0-9]*\) test.*/\1/p' | tail -1)
    p=${p:-0}
    f=${f:-0}
    k=${k:-0}
    skipped=$((skipped + k))
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        echo "suite $(basename "$t") exited with status $rc" >&2
        f=1
    fi
    if [ "$p" -eq 0 ] && [ "$f" -eq 0 ] && [ "$k" -eq 0 ]; then
        echo "suite $(basename "$t") ran no test" >&2
        f=1
    fi
    pass=$((pass + p))
    fail=$((fail + f))
done
[ "$skipped" -gt 0 ] && echo "($skipped skipped: see the suites' messages)"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

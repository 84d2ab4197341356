#!/usr/bin/env bash
# make target-check: the float32 target library must not need soft double,
# the heap, stdio or double libm - neither in its own references nor
# through what they pull in when linked (libgcc implements some float
# helpers with double arithmetic: (int64_t)float, __aeabi_f2lz, is one).
#   1. direct: the undefined symbols of libselfcal.a (-O2 and -Os);
#   2. as linked: an image that keeps every public function of the library
#      alive (with startup.o, port_m4.o, newlib-nano libm/libc and libgcc,
#      --gc-sections), whose symbols are checked, and for each forbidden
#      one the chain of archive members that pulled it in (from the map).
# Usage: target_check.sh TARGET_BUILD CROSS_PREFIX "CC CPPFLAGS ARCHFLAGS"
# Exit status 0 clean, 1 a forbidden symbol, 2 a build step failed.
set -uo pipefail
T=$1
cross=$2
cc=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ldflags="-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -nostartfiles --specs=nano.specs -T port/cortex-m4/mps2_an386.ld -Wl,--gc-sections"
# soft double (EABI and generic libgcc names), heap, stdio, double libm, exit
forbidden='^(__aeabi_(d[a-z0-9]*|cd[a-z]*|f2d|i2d|ui2d|l2d|ul2d)|__[a-z]*df[0-9]|__(extendsfdf|truncdfsf)2|malloc|free|calloc|realloc|_sbrk|sbrk|_malloc_r|_free_r|_calloc_r|_realloc_r|memalign|posix_memalign|printf|fprintf|sprintf|snprintf|vprintf|vsnprintf|puts|fputs|putchar|fopen|fwrite|fread|_write|_read|_open|sin|cos|tan|sqrt|atan2|atan|asin|acos|exp|log|log10|pow|floor|ceil|fabs|fmod|exit|abort)$'
status=0

for o in O2 Os; do
    a=$T/$o/libselfcal.a
    und=$("${cross}nm" -u "$a" | awk 'NF >= 2 {print $2}' | sort -u)
    bad=$(printf '%s\n' "$und" | grep -E "$forbidden" | tr '\n' ' ')
    if [ -n "$bad" ]; then
        echo "target-check: $a references: $bad" >&2
        status=1
    else
        echo "target-check: $a (direct): no soft double, no heap, no stdio; it needs:" \
            $(printf '%s\n' "$und" | grep -v '^sc_' | tr '\n' ' ')
    fi

    # as linked
    syms=$("${cross}nm" -g --defined-only "$a" | awk '$2 == "T" {print $3}' | sort -u)
    {
        for s in $syms; do echo "extern char $s[];"; done
        echo "void *const keep[] = {"
        for s in $syms; do echo "    $s,"; done
        echo "};"
        echo "int main(void) { return ((volatile void *const *)keep)[0] == 0; }"
    } >"$tmp/probe.c"
    if ! $cc -w -c "$tmp/probe.c" -o "$tmp/probe.o" \
        || ! "${cross}gcc" $ldflags -Wl,-Map="$tmp/probe.map" "$tmp/probe.o" "$T/port/port_m4.o" \
            "$T/port/startup.o" "$a" -lm -lc -lgcc -o "$tmp/probe.elf"; then
        echo "target-check: could not link the probe image for $a" >&2
        exit 2
    fi
    bad=$("${cross}nm" "$tmp/probe.elf" | awk '{print $NF}' | grep -E "$forbidden" | sort -u | tr '\n' ' ')
    if [ -z "$bad" ]; then
        echo "target-check: $a (as linked, every public function kept): no soft double, no heap, no stdio"
        continue
    fi
    status=1
    echo "target-check: $a AS LINKED pulls in: $bad" >&2
    # who pulled them: "Archive member included to satisfy reference by file (symbol)"
    awk -v forbidden="$forbidden" '
        /^Archive member included/ { on = 1; next }
        on && /^(Discarded input sections|Memory Configuration|Allocating common)/ { on = 0 }
        !on { next }
        /^[^ ]/ { m = $1; next }
        /^ +[^ ]/ && m != "" {
            r = $1; s = $2; gsub(/[()]/, "", s)
            by[m] = r; sym[m] = s; order[++n] = m; m = ""
        }
        function short(x) { sub(/.*\//, "", x); return x }
        END {
            for (i = 1; i <= n; i++) {
                mm = order[i]
                if (sym[mm] !~ forbidden) continue
                chain = sym[mm] " (" short(mm) ")"; cur = by[mm]; guard = 0
                while ((cur in by) && guard++ < 20) { chain = sym[cur] " (" short(cur) ") -> " chain; cur = by[cur] }
                print "  " short(cur) " -> " chain
            }
        }' "$tmp/probe.map" | sort -u >&2
done
exit $status

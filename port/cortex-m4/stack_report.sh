#!/usr/bin/env bash
# Worst-case stack of every public entry point of the target library, from
# the compiler's own numbers plus the call graph:
#   - frame of each library function: -fstack-usage (the .su data, carried
#     in the -fcallgraph-info=su .ci files next to the objects);
#   - calls of each library function: the .ci call graph (source level,
#     after inlining) UNION the bl/b.w targets in the linked image (which
#     adds the helpers the back end calls, e.g. __aeabi_f2lz);
#   - functions outside the library (newlib libm/libc, libgcc): frame and
#     calls from the linked image's disassembly (push/vpush/stmdb/sub sp
#     in the running sp offset, its maximum over the body);
#   - indirect calls (only sc_store's storage callbacks): the deepest of the
#     port's sc_port_storage_read/prog/erase in the image.
# worst(f) = frame(f) + max over callees worst(callee); recursion would be
# reported (there is none). The result is an upper bound over all paths,
# including paths no input takes.
#
# Usage: stack_report.sh LIB_OBJ_DIR IMAGE.elf CROSS_PREFIX [LIMIT]
# (LIMIT: bytes per public call; default: the stack.* goal of bench/goals.txt)
set -euo pipefail
dir=$1
elf=$2
cross=${3:-arm-none-eabi-}
. "$(dirname "$0")/../../scripts/bench_lib.sh"
limit=${4:-$(bench_goal stack.sc_step)}
limit=${limit:-1024}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

shopt -s nullglob
cis=("$dir"/*.ci)
if [ "${#cis[@]}" -eq 0 ]; then
    echo "stack_report: no .ci files in $dir (build with -fcallgraph-info=su)" >&2
    exit 2
fi
cat "${cis[@]}" >"$tmp/ci"
"${cross}objdump" -d --no-show-raw-insn "$elf" >"$tmp/dis"
"${cross}nm" -g --defined-only "$dir"/../libselfcal.a 2>/dev/null | awk '$2 == "T" {print $3}' \
    | sort -u >"$tmp/entries"

awk -v limit="$limit" -v ENTRIES="$tmp/entries" '
function basename_of(t,   i) { i = index(t, ":"); while (i > 0) { t = substr(t, i + 1); i = index(t, ":") } return t }
function nregs(s,   n, parts, i, a, b, lo, hi) {
    # "{r4, r5, lr}" or "{d8-d10}" -> register count
    gsub(/[{} ]/, "", s); n = 0
    k = split(s, parts, ",")
    for (i = 1; i <= k; i++) {
        if (index(parts[i], "-") > 0) {
            split(parts[i], a, "-"); lo = a[1]; hi = a[2]
            gsub(/[^0-9]/, "", lo); gsub(/[^0-9]/, "", hi)
            n += hi - lo + 1
        } else if (parts[i] != "") n++
    }
    return n
}
function imm(s) { sub(/.*#/, "", s); sub(/[^0-9].*/, "", s); return s + 0 }
# ---- .ci: frames (.su) and edges of the library
FILENAME ~ /\/ci$/ {
    if ($0 ~ /^node:/) {
        t = $0; sub(/.*title: "/, "", t); sub(/".*/, "", t)
        if (match($0, /\\n[0-9]+ bytes \([a-z,]+\)/)) {
            s = substr($0, RSTART + 2, RLENGTH - 2)
            split(s, w, " "); frame[t] = w[1] + 0; libfn[t] = 1
            if (s !~ /\(static\)/) dyn[t] = s
            b = basename_of(t)
            if (b in title_of && title_of[b] != t) dup[b] = 1
            title_of[b] = t
        }
    } else if ($0 ~ /^edge:/) {
        s = $0; sub(/.*sourcename: "/, "", s); sub(/".*/, "", s)
        d = $0; sub(/.*targetname: "/, "", d); sub(/".*/, "", d)
        key = s SUBSEP d
        if (!(key in seen)) { seen[key] = 1; ncall[s]++; call[s, ncall[s]] = d }
    }
    next
}
# ---- disassembly of the image: frames and calls of every function
FILENAME ~ /\/dis$/ {
    if ($0 ~ /^[0-9a-f]+ <[^>]+>:$/) {
        fn = $0; sub(/^[0-9a-f]+ </, "", fn); sub(/>:$/, "", fn)
        depth = 0; dframe[fn] = 0; indisasm[fn] = 1
        next
    }
    if (fn == "" || $0 !~ /^ +[0-9a-f]+:\t/) next
    n = split($0, f, "\t"); op = f[2]; args = (n >= 3 ? f[3] : "")
    sub(/ *@.*/, "", args)
    delta = 0
    if (op ~ /^push/ || (op ~ /^stmdb/ && args ~ /^sp!/)) delta = 4 * nregs(substr(args, index(args, "{")))
    else if (op ~ /^vpush/ || (op ~ /^vstmdb/ && args ~ /^sp!/)) delta = (args ~ /d[0-9]/ ? 8 : 4) * nregs(substr(args, index(args, "{")))
    else if (op ~ /^sub/ && args ~ /^sp, /) { if (args ~ /#/) delta = imm(args); else dynd[fn] = 1 }
    else if (op ~ /^str/ && args ~ /\[sp, #-[0-9]+\]!/) { a = args; sub(/.*\[sp, #-/, "", a); delta = a + 0 }
    else if (op ~ /^pop/ || (op ~ /^ldmia/ && args ~ /^sp!/)) delta = -4 * nregs(substr(args, index(args, "{")))
    else if (op ~ /^vpop/) delta = -(args ~ /d[0-9]/ ? 8 : 4) * nregs(substr(args, index(args, "{")))
    else if (op ~ /^add/ && args ~ /^sp, / && args ~ /#/) delta = -imm(args)
    else if (op ~ /^ldr/ && args ~ /\[sp\], #[0-9]+/) { a = args; sub(/.*\[sp\], #/, "", a); delta = -(a + 0) }
    depth += delta
    if (depth > dframe[fn]) dframe[fn] = depth
    if (op ~ /^blx/ && args ~ /^r[0-9]/) indirect[fn] = 1
    else if (op ~ /^(bl|b|b\.w|b\.n|bl\.w)$/ && args ~ /<[^>+]+>$/) {
        t = args; sub(/.*</, "", t); sub(/>$/, "", t)
        if (t != fn) {
            key = fn SUBSEP t
            if (!(key in dseen)) { dseen[key] = 1; nd[fn]++; dcall[fn, nd[fn]] = t }
        }
    }
    next
}
# worst case of an image function (outside the library)
function wimg(f,   i, m, c, v) {
    if (prune != "" && f == prune) return 0
    if (f in wi) return wi[f]
    if (f in onstack_i) { recursion = recursion " " f; return 0 }
    onstack_i[f] = 1; m = 0; via_i[f] = ""
    for (i = 1; i <= nd[f]; i++) {
        c = dcall[f, i]; v = (c in title_of) ? wlib(title_of[c]) : wimg(c)
        if (v > m) { m = v; via_i[f] = c }
    }
    if (f in indirect) unknown = unknown " " f "(indirect)"
    delete onstack_i[f]
    wi[f] = dframe[f] + m
    return wi[f]
}
function callee_depth(c,   v) {
    if (c == "__indirect_call") return port_cb
    if (c in libfn) return wlib(c)
    if (c in indisasm) return wimg(c)
    if (c in title_of) return wlib(title_of[c])
    return 0 # a builtin expanded inline (memset of a constant size, ...)
}
function wlib(t,   i, m, c, v, b) {
    if (t in wl) return wl[t]
    if (t in onstack_l) { recursion = recursion " " t; return 0 }
    onstack_l[t] = 1; m = 0; via_l[t] = ""
    for (i = 1; i <= ncall[t]; i++) {
        c = call[t, i]; v = callee_depth(c)
        if (v > m) { m = v; via_l[t] = c }
    }
    b = basename_of(t)
    for (i = 1; i <= nd[b]; i++) {
        c = dcall[b, i]; v = (c in title_of) ? wlib(title_of[c]) : wimg(c)
        if (v > m) { m = v; via_l[t] = c }
    }
    delete onstack_l[t]
    wl[t] = frame[t] + m
    return wl[t]
}
function path(t,   p, c, guard) {
    p = basename_of(t); guard = 0
    while (guard++ < 40) {
        if (t in via_l) c = via_l[t]; else if (t in via_i) c = via_i[t]; else break
        if (c == "") break
        if (c == "__indirect_call") { p = p " > (storage callback)"; break }
        p = p " > " basename_of(c)
        if (c in title_of) c = title_of[c]
        t = c
    }
    return p
}
END {
    port_cb = 0
    split("sc_port_storage_read sc_port_storage_prog sc_port_storage_erase", cb, " ")
    for (i = 1; i <= 3; i++) if ((cb[i] in indisasm) && wimg(cb[i]) > port_cb) port_cb = wimg(cb[i])
    # cross-check: the .su frame against the disassembly of the same function
    mism = 0; nlib = 0
    for (t in libfn) {
        b = basename_of(t)
        if (b in indisasm && !(b in dup)) { nlib++; if (dframe[b] != frame[t]) { mism++; mm = mm " " b "(" frame[t] "/" dframe[b] ")" } }
    }
    while ((getline e < ENTRIES) > 0) ent[++ne] = e
    # pass 1: every path; pass 2: without the newlib large-argument reduction
    for (i = 1; i <= ne; i++) if (ent[i] in libfn) rowa[i] = wlib(ent[i])
    delete wl; delete wi; delete via_l; delete via_i
    prune = "__kernel_rem_pio2f"
    for (i = 1; i <= ne; i++) if (ent[i] in libfn) row[i] = wlib(ent[i])
    printf "%-30s %6s %8s %8s  %s\n", "public entry point", "frame", "all", "feasible", "deepest feasible path"
    over = 0; overa = 0
    for (k = 1; k <= ne; k++) {
        best = -1; bi = 0
        for (i = 1; i <= ne; i++) if ((i in row) && !(i in done) && row[i] > best) { best = row[i]; bi = i }
        if (bi == 0) break
        done[bi] = 1; e = ent[bi]
        printf "%-30s %6d %8d %8d  %s\n", e, frame[e], rowa[bi], row[bi], path(e)
        if (row[bi] > limit) { over++; overs = overs " " e }
        if (rowa[bi] > limit) { overa++; oversa = oversa " " e }
        if (row[bi] > maxw) { maxw = row[bi]; maxe = e }
    }
    printf "frame: own frame (-fstack-usage); all: worst case over every call path; feasible: the same\n"
    printf "without the newlib __kernel_rem_pio2f (Payne-Hanek reduction, taken only for |x| > 2^7 pi/2;\n"
    printf "the library sinf/cosf arguments are bounded: Earth-rotation angle reduced modulo 2 pi,\n"
    printf "latitude <= pi/2, fold rotations well under 1 rad; only sc_quat_from_rotvec, public, takes any angle)\n"
    printf "over every path: %s\n", overa == 0 ? "all public calls <= " limit " bytes" : "over " limit " bytes:" oversa
    printf "deepest public call (feasible): %s, %d bytes; goal <= %d bytes per public call: %s\n", maxe, maxw, limit, over == 0 ? "met" : "MISSED by" overs
    printf "storage callbacks assumed to be the port'"'"'s sc_port_storage_* (%d bytes deep in this image)\n", port_cb
    printf ".su frames checked against the disassembly: %d functions, %d differ%s\n", nlib, mism, mm
    for (t in dyn) printf "dynamic stack in %s: %s\n", t, dyn[t]
    if (recursion != "") printf "RECURSION (not bounded):%s\n", recursion
    if (unknown != "") printf "indirect calls outside the library (not followed):%s\n", unknown
}
' "$tmp/ci" "$tmp/dis"

#!/usr/bin/env bash
# compare_peer.sh RESULT PEER.tsv [PEER_NAME]: a calibration's estimates beside a peer's,
# as a Markdown table: the difference in units of the combined sigma
# sqrt(sigma^2 + u_peer^2), and how many are within 3 of it. RESULT is
# host_sim's result JSON, or a TSV "name value sigma" (tools/import/rest_fit;
# it has no health). Exit 0 when all are within 3 and health is ok (or
# absent), 1 otherwise.
set -eu
json=$1
peer=$2
pname=${3:-peer}
if grep -q '"parameters"' "$json"; then
    health=$(grep -o '"health": "[a-z_]*"' "$json" | head -1 | sed 's/.*: "//; s/"//')
else
    health=-
fi
awk -v health="$health" -v pname="$pname" '
FNR == NR {
    if ($0 ~ /^#/ || NF < 3) next
    pv[$1] = $2; pu[$1] = $3; order[++n] = $1
    next
}
health == "-" && $0 !~ /^#/ && NF >= 3 && $3 != "held" {
    est[$1] = $2 + 0; sig[$1] = $3 + 0
}
/"name": ".*"estimate": / {
    name = $0; sub(/.*"name": "/, "", name); sub(/".*/, "", name)
    e = $0; sub(/.*"estimate": /, "", e); sub(/,.*/, "", e)
    s = $0; sub(/.*"sigma": /, "", s); sub(/,.*/, "", s)
    est[name] = e + 0; sig[name] = s + 0
}
END {
    printf "| parameter | %s | sigma | %s | %s uncertainty | difference / combined sigma |\n", health == "-" ? "rest_fit" : "selfcal", pname, pname
    printf "|---|---:|---:|---:|---:|---:|\n"
    ok = 0
    for (i = 1; i <= n; i++) {
        k = order[i]
        if (!(k in est)) { printf "| %s | missing | | | | |\n", k; continue }
        c = sqrt(sig[k] ^ 2 + pu[k] ^ 2)
        r = (est[k] - pv[k]) / c
        a = r < 0 ? -r : r
        if (a <= 3) ok++
        printf "| %s | %.6g | %.3g | %.6g | %.3g | %+.2f%s |\n", k, est[k], sig[k], pv[k], pu[k], r, a <= 3 ? "" : " **out**"
    }
    printf "\n%s%d of %d within 3 combined sigmas\n", health == "-" ? "" : "health " health "; ", ok, n
    exit !(ok == n && (health == "ok" || health == "-"))
}' "$peer" "$json"

/* sch_netdiag.c - explaining LCM open failures (sch_netdiag.h). */
#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>
#include "sch_netdiag.h"
#include "sch_channels.h"

void sch_netdiag_effective_url(const char *url, char *out, size_t n)
{
    const char *env = getenv("LCM_DEFAULT_URL");
    if (url == NULL || url[0] == 0) {
        url = env != NULL && env[0] != 0 ? env : SCH_LCM_DEFAULT_URL;
    }
    snprintf(out, n, "%s", url);
}

/* Group address and port of a udpm URL; 0 on success. */
static int parse_udpm(const char *url, struct sockaddr_in *sa)
{
    char host[64];
    const char *p, *end;
    size_t len;
    long port = 7667;
    if (strncmp(url, "udpm://", 7) != 0) {
        return -1;
    }
    p = url + 7;
    end = p + strcspn(p, ":?");
    len = (size_t)(end - p);
    if (len == 0) {
        p = "239.255.76.67";
        len = strlen(p);
    }
    if (len >= sizeof host) {
        return -1;
    }
    memcpy(host, p, len);
    host[len] = 0;
    if (*end == ':') {
        port = strtol(end + 1, NULL, 10);
    }
    memset(sa, 0, sizeof *sa);
    sa->sin_family = AF_INET;
    sa->sin_port = htons((uint16_t)port);
    return inet_pton(AF_INET, host, &sa->sin_addr) == 1 ? 0 : -1;
}

int sch_netdiag_mcast_routable(const char *url)
{
    char eff[512];
    struct sockaddr_in sa;
    int fd, rc;
    sch_netdiag_effective_url(url, eff, sizeof eff);
    if (parse_udpm(eff, &sa) != 0) {
        return -1;
    }
    fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0) {
        return -1;
    }
    /* connect() on a UDP socket only looks the route up */
    rc = connect(fd, (const struct sockaddr *)&sa, sizeof sa);
    close(fd);
    return rc == 0 ? 1 : 0;
}

void sch_netdiag_explain(const char *url, char *err, size_t n)
{
    char eff[512];
    sch_netdiag_effective_url(url, eff, sizeof eff);
    switch (sch_netdiag_mcast_routable(url)) {
    case 0:
        snprintf(err, n,
                 "cannot open LCM '%s': there is no route for its UDP multicast group on "
                 "this machine (or network namespace). Add one on loopback, as root:\n"
                 "    ip link set lo up; ip link set lo multicast on; "
                 "ip route add 224.0.0.0/4 dev lo\n"
                 "or use another provider (a log file: --log FILE).",
                 eff);
        break;
    case 1:
        snprintf(err, n,
                 "cannot open LCM '%s' although its multicast group is routable: check the "
                 "URL's options, that the port is free to bind, and LCM's own message above.",
                 eff);
        break;
    default:
        snprintf(err, n,
                 "cannot open LCM '%s': check the URL (providers: udpm://, memq://, "
                 "file://, tcpq://) and LCM's own message above.",
                 eff);
        break;
    }
}

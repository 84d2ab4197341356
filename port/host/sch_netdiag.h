/*
 * sch_netdiag.h - why an LCM URL cannot be opened, in words a user can act
 * on. The common case: UDP multicast (LCM's default provider) needs a route
 * for the group, which a machine or network namespace with only loopback
 * lacks; LCM then refuses to start ("LCM requires a valid multicast route").
 */
#ifndef SCH_NETDIAG_H
#define SCH_NETDIAG_H

#include <stddef.h>

/* The URL LCM uses for `url` (NULL or "": $LCM_DEFAULT_URL, else LCM's
 * default), copied to out. */
void sch_netdiag_effective_url(const char *url, char *out, size_t n);

/* For a udpm:// URL: 1 if its multicast group is routable from here, 0 if
 * not (no route), -1 if the URL is not udpm or cannot be parsed. */
int sch_netdiag_mcast_routable(const char *url);

/* Writes a one-paragraph explanation of an lcm_create(url) failure. */
void sch_netdiag_explain(const char *url, char *err, size_t n);

#endif /* SCH_NETDIAG_H */

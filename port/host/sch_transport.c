/* sch_transport.c - live LCM and LCM log files behind one interface. */
#include <errno.h>
#include <regex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <lcm/lcm.h>
#include <lcm/eventlog.h>
#include "sch_transport.h"
#include "sch_logread.h"
#include "sch_netdiag.h"

struct sch_transport {
    sch_mode_t mode;
    lcm_t *lcm;
    lcm_subscription_t *sub;
    lcm_eventlog_t *wlog;
    sch_logread_t rlog;
    regex_t re;
    int have_re;
    sch_recv_fn fn;
    void *user;
    sch_transport_stats_t st;
};

/* url with recv_buf_size=bytes added if it is udpm and lacks one. */
static void with_recv_buf(const char *url, int bytes, char *out, size_t n)
{
    char eff[512];
    sch_netdiag_effective_url(url, eff, sizeof eff);
    if (bytes > 0 && strncmp(eff, "udpm://", 7) == 0 && strstr(eff, "recv_buf_size=") == NULL) {
        snprintf(out, n, "%s%crecv_buf_size=%d", eff, strchr(eff, '?') != NULL ? '&' : '?',
                 bytes);
    } else {
        snprintf(out, n, "%s", eff);
    }
}

sch_transport_t *sch_open_live(const char *url, int recv_buf_bytes, char *err, size_t errlen)
{
    sch_transport_t *t = calloc(1, sizeof *t);
    char u[600];
    if (t == NULL) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    with_recv_buf(url, recv_buf_bytes, u, sizeof u);
    t->mode = SCH_LIVE;
    t->lcm = lcm_create(u);
    if (t->lcm == NULL) {
        sch_netdiag_explain(url, err, errlen);
        free(t);
        return NULL;
    }
    return t;
}

sch_transport_t *sch_open_log(const char *path, int write, char *err, size_t errlen)
{
    sch_transport_t *t = calloc(1, sizeof *t);
    if (t == NULL) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    if (write) {
        t->mode = SCH_LOG_WRITE;
        t->wlog = lcm_eventlog_create(path, "w");
        if (t->wlog == NULL) {
            snprintf(err, errlen, "cannot create log file '%s': %s", path, strerror(errno));
            free(t);
            return NULL;
        }
    } else {
        t->mode = SCH_LOG_READ;
        if (sch_logread_open(&t->rlog, path) != 0) {
            const int e = errno;
            snprintf(err, errlen, "cannot open log file '%s': %s", path,
                     e == EISDIR ? "a directory, not a log file"
                     : e == EINVAL ? "not a regular file (a device, pipe or socket)"
                                   : strerror(e));
            free(t);
            return NULL;
        }
    }
    return t;
}

sch_mode_t sch_mode(const sch_transport_t *t)
{
    return t->mode;
}

static void on_lcm_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    sch_transport_t *t = user;
    t->fn(t->user, channel, (const uint8_t *)rbuf->data, (int)rbuf->data_size);
}

int sch_subscribe(sch_transport_t *t, const char *regex, int queue_capacity, sch_recv_fn fn,
                  void *user)
{
    if (t->fn != NULL || fn == NULL || t->mode == SCH_LOG_WRITE) {
        return -1;
    }
    t->fn = fn;
    t->user = user;
    if (t->mode == SCH_LIVE) {
        t->sub = lcm_subscribe(t->lcm, regex, on_lcm_message, t);
        if (t->sub == NULL) {
            return -1;
        }
        return lcm_subscription_set_queue_capacity(t->sub, queue_capacity) == 0 ? 0 : -1;
    } else {
        size_t n = strlen(regex) + 5;
        char *anchored = malloc(n);
        int rc;
        if (anchored == NULL) {
            return -1;
        }
        snprintf(anchored, n, "^(%s)$", regex);
        rc = regcomp(&t->re, anchored, REG_EXTENDED | REG_NOSUB);
        free(anchored);
        t->have_re = rc == 0;
        return rc == 0 ? 0 : -1;
    }
}

int sch_publish(sch_transport_t *t, const char *channel, const void *data, int len,
                int64_t utime)
{
    if (t->mode == SCH_LIVE) {
        return lcm_publish(t->lcm, channel, data, (unsigned int)len) == 0 ? 0 : -1;
    }
    if (t->mode == SCH_LOG_WRITE) {
        lcm_eventlog_event_t ev;
        memset(&ev, 0, sizeof ev);
        ev.timestamp = utime;
        ev.channellen = (int32_t)strlen(channel);
        ev.datalen = len;
        ev.channel = (char *)channel;
        ev.data = (void *)data;
        return lcm_eventlog_write_event(t->wlog, &ev) == 0 ? 0 : -1;
    }
    return -1;
}

int sch_poll(sch_transport_t *t, int timeout_ms)
{
    if (t->mode == SCH_LIVE) {
        const int rc = lcm_handle_timeout(t->lcm, timeout_ms);
        return rc > 0 ? 1 : (rc == 0 ? 0 : -2);
    }
    if (t->mode == SCH_LOG_READ) {
        if (sch_logread_next(&t->rlog) != 1) {
            return -1;
        }
        t->st.events++;
        if (t->fn != NULL && t->have_re && regexec(&t->re, t->rlog.channel, 0, NULL, 0) == 0) {
            t->fn(t->user, t->rlog.channel, t->rlog.data, (int)t->rlog.datalen);
        } else {
            t->st.other_channels++;
        }
        return 1;
    }
    return -2;
}

double sch_progress(const sch_transport_t *t)
{
    return t->mode == SCH_LOG_READ ? sch_logread_progress(&t->rlog) : -1.0;
}

void sch_stats(const sch_transport_t *t, sch_transport_stats_t *out)
{
    *out = t->st;
    if (t->mode == SCH_LOG_READ) {
        out->resyncs = t->rlog.resyncs;
        out->skipped_bytes = t->rlog.skipped_bytes;
        out->truncated = t->rlog.truncated;
        out->n_damage = t->rlog.n_damage;
        memcpy(out->damage, t->rlog.damage, sizeof out->damage);
    }
}

void sch_close(sch_transport_t *t)
{
    if (t == NULL) {
        return;
    }
    if (t->lcm != NULL) {
        if (t->sub != NULL) {
            lcm_unsubscribe(t->lcm, t->sub);
        }
        lcm_destroy(t->lcm);
    }
    if (t->wlog != NULL) {
        lcm_eventlog_destroy(t->wlog);
    }
    if (t->mode == SCH_LOG_READ) {
        sch_logread_close(&t->rlog);
    }
    if (t->have_re) {
        regfree(&t->re);
    }
    free(t);
}

/*
 * sch_transport.h - where host programs' LCM messages come from and go to:
 * live LCM (any provider URL), or an LCM log file (read, or written in the
 * lcm-logger format). Above this, live and log runs share one code path:
 * the receiver gets (channel, bytes) in order and nothing else.
 */
#ifndef SCH_TRANSPORT_H
#define SCH_TRANSPORT_H

#include <stddef.h>
#include <stdint.h>
#include "sch_logread.h"

typedef struct sch_transport sch_transport_t;

typedef enum { SCH_LIVE = 0, SCH_LOG_READ = 1, SCH_LOG_WRITE = 2 } sch_mode_t;

/* One received message; data is valid during the call only. */
typedef void (*sch_recv_fn)(void *user, const char *channel, const uint8_t *data, int len);

/* Live LCM on url (NULL or "": $LCM_DEFAULT_URL, else LCM's default). For
 * a receiver, recv_buf_bytes > 0 asks for that kernel receive buffer on a
 * udpm:// URL that does not set recv_buf_size itself (LCM leaves the
 * system default, about 200 KB: a few tens of milliseconds at IMU rates;
 * the kernel caps it at net.core.rmem_max and LCM then warns). On failure
 * returns NULL and explains why in err (for UDP multicast: whether the
 * group has a route, and the command that adds one). */
sch_transport_t *sch_open_live(const char *url, int recv_buf_bytes, char *err, size_t errlen);

/* An LCM log file, read (write = 0) or created (write = 1). */
sch_transport_t *sch_open_log(const char *path, int write, char *err, size_t errlen);

sch_mode_t sch_mode(const sch_transport_t *t);

/* Delivers every message whose channel matches `regex` (POSIX extended,
 * anchored at both ends, as LCM does) to fn. Live: one LCM subscription
 * whose queue holds queue_capacity messages (LCM's default of 30 drops
 * samples at IMU rates). One subscription per transport. 0 or -1. */
int sch_subscribe(sch_transport_t *t, const char *regex, int queue_capacity, sch_recv_fn fn,
                  void *user);

/* Publishes (live) or appends an event stamped `utime` (log write). 0 or -1. */
int sch_publish(sch_transport_t *t, const char *channel, const void *data, int len,
                int64_t utime);

/* Waits up to timeout_ms (live) for one message and delivers it.
 * Returns 1 (one message or log event consumed), 0 (timeout), -1 (end of
 * the log), -2 (error). */
int sch_poll(sch_transport_t *t, int timeout_ms);

/* Log read: share of the file consumed (0..1); live: -1. */
double sch_progress(const sch_transport_t *t);

/* What the transport itself saw (log read only; zeros otherwise). */
typedef struct {
    long events;          /* log events read */
    long other_channels;  /* events on channels not subscribed */
    long resyncs;         /* damaged regions (event headers) skipped */
    long long skipped_bytes;
    int truncated;        /* the log ended inside an event */
    int n_damage;         /* the first regions: offset and length */
    sch_log_damage_t damage[SCH_LOG_DAMAGE_MAX];
} sch_transport_stats_t;

void sch_stats(const sch_transport_t *t, sch_transport_stats_t *out);

void sch_close(sch_transport_t *t);

#endif /* SCH_TRANSPORT_H */

/* hs_checkpoint.c - checkpoints of a host_sim run (hs_checkpoint.h). */
#include <errno.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "hs_checkpoint.h"
#include "sch_text.h"
#include "hs_json.h"
#include "sc_crc.h"
#include "sch_transport.h"
#include "sch_channels.h"
#include "sch_time.h"

#define ERASE_BYTES 4096u
#define PROG_BYTES 8u
#define ALIGN16(x) (((x) + 15u) & ~(size_t)15u)

/* The record's head; the units follow. */
typedef struct {
    uint32_t magic, version;
    uint32_t head_bytes, unit_bytes, ck_bytes;   /* this build's sizes */
    int32_t n_units;
    int32_t live;                   /* 1: taken from a live stream */
    uint32_t msg_crc;               /* CRC-32 of the last message before it */
    int64_t delivered;              /* messages delivered before it */
    int64_t next_utime;             /* the next save's stream time */
    int64_t stream_utime;           /* the newest sample of any unit */
    double stream_s;                /* stream time covered, s */
    hs_intake_stats_t st;
    int32_t have_tt_seq, last_tt_seq;
    long too_many_units, unknown_unit, bad_config;
    /* issue 13: refused configurations per unit_id, evictions, time jumps */
    hs_refused_t refused[HS_REFUSED_IDS];
    int32_t n_refused;
    long refused_other, evicted, time_jumps;
} ck_head_t;

static size_t unit_stride(void)
{
    return ALIGN16(sizeof(hs_unit_t)) + ALIGN16(sc_checkpoint_size());
}

static size_t record_bytes(int n_units)
{
    return ALIGN16(sizeof(ck_head_t)) + (size_t)n_units * unit_stride();
}

uint32_t hs_ckpt_slot_bytes(void)
{
    /* payload offset with an 8-byte program unit: 8 + 32 = 40; 64 is ample */
    const size_t b = record_bytes(HS_MAX_UNITS) + 64u;
    return (uint32_t)((b + ERASE_BYTES - 1u) / ERASE_BYTES * ERASE_BYTES);
}

uint32_t hs_ckpt_device_bytes(void)
{
    return 2u * hs_ckpt_slot_bytes();
}

const char *hs_ckpt_resume_name(hs_ckpt_resume_t r)
{
    static const char *const k[] = {"off",     "resumed", "none",     "torn",
                                    "corrupt", "format",  "mismatch", "error"};
    return (unsigned)r < sizeof k / sizeof k[0] ? k[r] : "?";
}

const char *hs_ckpt_slot_name(hs_slot_state_t s)
{
    static const char *const k[] = {"erased", "valid", "torn", "corrupt", "foreign", "unread"};
    return (unsigned)s < sizeof k / sizeof k[0] ? k[s] : "?";
}

/* ---------------------------------------------------------------- device */

/* The store's writes go through these: the POSIX port's device is opened
 * without its fdatasync after every program call (some 550 per save of two
 * units: seconds on a busy disk), and the barriers sc_store's power-cut
 * safety needs are kept here instead: the erased slot, the payload before
 * the header, the header before the commit word, the commit word itself
 * (4 fdatasyncs per save). A record still counts only when its commit word,
 * header CRC and payload CRC are all intact (sc_store.h). */
static int barrier(hs_ckpt_t *k)
{
    return !k->sync || fdatasync(k->dev.fd) == 0 ? 0 : SC_PORT_E_IO;
}

static int ck_read(void *ctx, uint32_t addr, void *buf, uint32_t len)
{
    hs_ckpt_t *k = ctx;
    return sc_port_storage_read(&k->dev, addr, buf, len);
}

static int ck_prog(void *ctx, uint32_t addr, const void *buf, uint32_t len)
{
    hs_ckpt_t *k = ctx;
    const int commit = addr == k->cfg.slot_addr[0] || addr == k->cfg.slot_addr[1];
    const int header = addr == k->cfg.slot_addr[0] + PROG_BYTES ||
                       addr == k->cfg.slot_addr[1] + PROG_BYTES;
    int rc;
    if ((commit || header) && barrier(k) != 0) {
        return SC_PORT_E_IO;
    }
    rc = sc_port_storage_prog(&k->dev, addr, buf, len);
    return rc == SC_PORT_OK && commit ? barrier(k) : rc;
}

static int ck_erase(void *ctx, uint32_t addr, uint32_t len)
{
    hs_ckpt_t *k = ctx;
    const int rc = sc_port_storage_erase(&k->dev, addr, len);
    return rc == SC_PORT_OK ? barrier(k) : rc;
}

static int geom_of(sc_port_storage_geom_t *g)
{
    g->size = hs_ckpt_device_bytes();
    g->erase_size = ERASE_BYTES;
    g->prog_size = PROG_BYTES;
    return 0;
}

int hs_ckpt_open(hs_ckpt_t *k, const char *dir, double every_s, int sync, char *err, size_t n)
{
    sc_port_storage_geom_t g;
    memset(k, 0, sizeof *k);
    k->dev.fd = -1;
    k->every_s = every_s;
    k->sync = sync;
    k->slot[0] = k->slot[1] = HS_SLOT_UNREAD;
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        snprintf(err, n, "--checkpoint: cannot create the directory '%s': %s", dir,
                 strerror(errno));
        return -1;
    }
    if (snprintf(k->path, sizeof k->path, "%s/%s", dir, HS_CKPT_FILE) >= (int)sizeof k->path) {
        snprintf(err, n, "--checkpoint: path too long");
        return -1;
    }
    geom_of(&g);
    if (sc_posix_storage_open(&k->dev, k->path, &g, 1, 0) != SC_PORT_OK) {
        snprintf(err, n, "--checkpoint: cannot open '%s': %s", k->path, strerror(errno));
        return -1;
    }
    if (sc_port_store_config(&k->cfg, &k->dev, 0u, hs_ckpt_slot_bytes()) != SC_PORT_OK) {
        snprintf(err, n, "--checkpoint: cannot lay out the store in '%s'", k->path);
        sc_posix_storage_close(&k->dev);
        return -1;
    }
    /* the port's layout, our callbacks (barriers above) */
    k->cfg.context = k;
    k->cfg.read = ck_read;
    k->cfg.prog = ck_prog;
    k->cfg.erase = ck_erase;
    if (sc_store_payload_offset(&k->cfg) != 5u * PROG_BYTES) {
        snprintf(err, n, "--checkpoint: unexpected store layout");
        sc_posix_storage_close(&k->dev);
        return -1;
    }
    k->rec_cap = record_bytes(HS_MAX_UNITS);
    k->rec = malloc(k->rec_cap);
    if (k->rec == NULL) {
        snprintf(err, n, "--checkpoint: out of memory");
        sc_posix_storage_close(&k->dev);
        return -1;
    }
    k->open = 1;
    return 0;
}

void hs_ckpt_close(hs_ckpt_t *k)
{
    if (k->open) {
        sc_posix_storage_close(&k->dev);
    }
    free(k->rec);
    free(k->last);
    k->rec = NULL;
    k->last = NULL;
    k->open = 0;
}

/* ------------------------------------------------------ slot inspection */

/* One slot's bytes as slot 0 of a two-slot memory device whose slot 1 is
 * erased: sc_store_find then judges that slot alone. */
typedef struct {
    const uint8_t *bytes;
    uint32_t slot;
} memdev_t;

static int mem_read(void *ctx, uint32_t addr, void *buf, uint32_t len)
{
    const memdev_t *m = ctx;
    uint32_t i;
    for (i = 0; i < len; i++) {
        const uint32_t a = addr + i;
        ((uint8_t *)buf)[i] = a < m->slot ? m->bytes[a] : 0xFFu;
    }
    return 0;
}

static int mem_refuse(void *ctx, uint32_t addr, const void *buf, uint32_t len)
{
    (void)ctx, (void)addr, (void)buf, (void)len;
    return -1;
}

static int mem_refuse_erase(void *ctx, uint32_t addr, uint32_t len)
{
    (void)ctx, (void)addr, (void)len;
    return -1;
}

static hs_slot_state_t classify(const uint8_t *bytes, uint32_t slot, uint32_t *seq)
{
    memdev_t m;
    sc_store_cfg_t c;
    sc_store_info_t info;
    uint32_t i;
    sc_status_t s;
    m.bytes = bytes;
    m.slot = slot;
    memset(&c, 0, sizeof c);
    c.context = &m;
    c.read = mem_read;
    c.prog = mem_refuse;
    c.erase = mem_refuse_erase;
    c.slot_addr[0] = 0;
    c.slot_addr[1] = slot;
    c.slot_size = slot;
    c.prog_size = PROG_BYTES;
    *seq = 0;
    s = sc_store_find(&c, HS_CKPT_TYPE, &info);
    if (s == SC_OK) {
        *seq = info.seq;
        return HS_SLOT_VALID;
    }
    if (s == SC_E_FORMAT) {
        return HS_SLOT_FOREIGN;
    }
    if (s == SC_E_CRC) {
        return HS_SLOT_CORRUPT;
    }
    for (i = 0; i < slot; i++) {
        if (bytes[i] != 0xFFu) {
            return HS_SLOT_TORN;
        }
    }
    return HS_SLOT_ERASED;
}

static int read_all(void *ctx, uint32_t addr, uint8_t *buf, uint32_t len)
{
    uint32_t off = 0;
    while (off < len) {
        const uint32_t k = len - off < 4096u ? len - off : 4096u;
        if (sc_port_storage_read(ctx, addr + off, buf + off, k) != SC_PORT_OK) {
            return -1;
        }
        off += k;
    }
    return 0;
}

static int inspect(sc_posix_storage_t *dev, hs_slot_state_t state[2], uint32_t seq[2])
{
    const uint32_t slot = hs_ckpt_slot_bytes();
    uint8_t *b = malloc(slot);
    int i, rc = 0;
    state[0] = state[1] = HS_SLOT_UNREAD;
    seq[0] = seq[1] = 0;
    if (b == NULL) {
        return -1;
    }
    for (i = 0; i < 2 && rc == 0; i++) {
        if (read_all(dev, (uint32_t)i * slot, b, slot) != 0) {
            rc = -1;
        } else {
            state[i] = classify(b, slot, &seq[i]);
        }
    }
    free(b);
    return rc;
}

int hs_ckpt_inspect_file(const char *path, hs_slot_state_t state[2], uint32_t seq[2])
{
    sc_posix_storage_t dev;
    sc_port_storage_geom_t g;
    struct stat st;
    int rc;
    state[0] = state[1] = HS_SLOT_UNREAD;
    if (stat(path, &st) != 0) {
        return -1; /* opening would create it */
    }
    geom_of(&g);
    if (sc_posix_storage_open(&dev, path, &g, 0, 0) != SC_PORT_OK) {
        return -1;
    }
    rc = inspect(&dev, state, seq);
    sc_posix_storage_close(&dev);
    return rc;
}

/* ---------------------------------------------------------------- resume */

static uint32_t crc_of(const uint8_t *p, size_t n)
{
    return ~sc_crc32_update(0xFFFFFFFFu, p, n);
}

/* The CRC of what hs_ckpt_message keeps of a message: channel, NUL, bytes. */
static int keep(uint8_t **buf, size_t *cap, size_t *len, const char *channel,
                const uint8_t *data, int n)
{
    const size_t lc = strlen(channel) + 1u, need = lc + (size_t)(n > 0 ? n : 0);
    if (need > *cap) {
        uint8_t *p = realloc(*buf, need * 2u);
        if (p == NULL) {
            return -1;
        }
        *buf = p;
        *cap = need * 2u;
    }
    memcpy(*buf, channel, lc);
    if (n > 0) {
        memcpy(*buf + lc, data, (size_t)n);
    }
    *len = need;
    return 0;
}

typedef struct {
    long want, seen;
    uint8_t *buf;
    size_t cap, len;
    int failed;
} log_probe_t;

static void probe_message(void *user, const char *channel, const uint8_t *data, int len)
{
    log_probe_t *p = user;
    if (++p->seen == p->want && keep(&p->buf, &p->cap, &p->len, channel, data, len) != 0) {
        p->failed = 1;
    }
}

/* 1 if the log's message number `delivered` has this CRC. */
static int log_matches(const char *path, long delivered, uint32_t crc, char *why, size_t n)
{
    char err[512];
    log_probe_t p;
    sch_transport_t *t = sch_open_log(path, 0, err, sizeof err);
    int rc, ok;
    memset(&p, 0, sizeof p);
    p.want = delivered;
    if (t == NULL || sch_subscribe(t, SCH_CH_CALIBRATOR_INPUT, 1, probe_message, &p) != 0) {
        snprintf(why, n, "cannot read the log to check it: %.180s", t == NULL ? err : "subscribe");
        if (t != NULL) {
            sch_close(t);
        }
        free(p.buf);
        return 0;
    }
    do {
        rc = sch_poll(t, 0);
    } while (rc == 1 && p.seen < p.want);
    sch_close(t);
    ok = p.seen == p.want && !p.failed && p.len > 0 && crc_of(p.buf, p.len) == crc;
    if (!ok) {
        if (p.seen < p.want) {
            snprintf(why, n, "the log has %ld messages, the record was taken after %ld",
                     p.seen, delivered);
        } else {
            snprintf(why, n, "message %ld of the log differs from the record's", delivered);
        }
    }
    free(p.buf);
    return ok;
}

static void clean_units(hs_units_t *units, hs_intake_t *in)
{
    const sc_grade_t grade = units->grade;
    const int64_t period = units->tick_period_us;
    const hs_tick_fn tick = units->tick;
    void *user = units->tick_user;
    hs_units_free(units);
    hs_units_init(units, grade, period, tick, user);
    hs_intake_init(in, units);
}

/* Restores the record in k->rec (len bytes); 0, or -1 with k->detail set. */
static int restore(hs_ckpt_t *k, size_t len, hs_units_t *units, hs_intake_t *in,
                   const char *log_path, hs_ckpt_resume_t *why)
{
    ck_head_t h;
    int i;
    *why = HS_CKPT_FORMAT;
    if (len < sizeof h) {
        snprintf(k->detail, sizeof k->detail, "record too short (%zu bytes)", len);
        return -1;
    }
    memcpy(&h, k->rec, sizeof h);
    if (h.magic != HS_CKPT_MAGIC || h.version != HS_CKPT_VERSION
        || h.head_bytes != (uint32_t)sizeof h || h.unit_bytes != (uint32_t)sizeof(hs_unit_t)
        || h.ck_bytes != (uint32_t)sc_checkpoint_size() || h.n_units < 0
        || h.n_units > HS_MAX_UNITS || len != record_bytes(h.n_units) || h.delivered < 0) {
        snprintf(k->detail, sizeof k->detail,
                 "record of another build or version of host_sim");
        return -1;
    }
    if (log_path != NULL) {
        if (h.live) {
            *why = HS_CKPT_MISMATCH;
            snprintf(k->detail, sizeof k->detail, "record of a live run, not of a log");
            return -1;
        }
        if (h.delivered > 0 && !log_matches(log_path, (long)h.delivered, h.msg_crc, k->detail,
                                            sizeof k->detail)) {
            *why = HS_CKPT_MISMATCH;
            return -1;
        }
    }
    for (i = 0; i < h.n_units; i++) {
        const uint8_t *b = k->rec + ALIGN16(sizeof h) + (size_t)i * unit_stride();
        hs_unit_t *u = &units->unit[i];
        sc_status_t s;
        memcpy(u, b, sizeof *u);
        u->cal = NULL;
        u->name[HS_NAME_MAX - 1] = 0; /* the store's CRC says intact, not sane */
        u->configured = u->configured != 0;
        units->n = i + 1;
        if (!u->configured) {
            continue;
        }
        u->cal = malloc(sizeof *u->cal);
        if (u->cal == NULL) {
            snprintf(k->detail, sizeof k->detail, "out of memory");
            *why = HS_CKPT_ERROR;
            return -1;
        }
        s = sc_checkpoint_load(u->cal, b + ALIGN16(sizeof(hs_unit_t)), sc_checkpoint_size());
        if (s != SC_OK) {
            snprintf(k->detail, sizeof k->detail,
                     "unit %d: the library refused its checkpoint (%s)", (int)u->unit_id,
                     s == SC_E_CRC ? "CRC" : "format or an unhealthy state");
            *why = s == SC_E_CRC ? HS_CKPT_CORRUPT : HS_CKPT_FORMAT;
            return -1;
        }
        /* unit order is the library's: sorted by unit_id, checked */
        if (i > 0 && units->unit[i - 1].unit_id >= u->unit_id) {
            snprintf(k->detail, sizeof k->detail, "units out of order");
            return -1;
        }
    }
    in->st = h.st;
    in->st.phase[sizeof in->st.phase - 1] = 0;
    in->have_tt_seq = h.have_tt_seq;
    in->last_tt_seq = h.last_tt_seq;
    units->too_many_units = h.too_many_units;
    units->unknown_unit = h.unknown_unit;
    units->bad_config = h.bad_config;
    units->n_refused = h.n_refused >= 0 && h.n_refused <= HS_REFUSED_IDS ? h.n_refused : 0;
    memcpy(units->refused, h.refused, sizeof units->refused);
    units->refused_other = h.refused_other;
    units->evicted = h.evicted;
    units->time_jumps = h.time_jumps;
    k->next_utime = h.next_utime;
    k->have_next = 1;
    k->skip = log_path != NULL ? (long)h.delivered : 0;
    k->delivered = 0;
    k->resumed_stream_s = h.stream_s;
    k->units_restored = h.n_units;
    return 0;
}

hs_ckpt_resume_t hs_ckpt_resume(hs_ckpt_t *k, hs_units_t *units, hs_intake_t *in,
                                const char *log_path)
{
    sc_store_info_t info;
    uint32_t len = 0;
    sc_status_t s;
    hs_ckpt_resume_t r = HS_CKPT_NONE;
    k->detail[0] = 0;
    if (inspect(&k->dev, k->slot, k->slot_seq) != 0) {
        r = HS_CKPT_ERROR;
        snprintf(k->detail, sizeof k->detail, "cannot read the file");
    } else {
        s = sc_store_load(&k->cfg, HS_CKPT_TYPE, k->rec, (uint32_t)k->rec_cap, &len, &info);
        if (s == SC_OK) {
            k->resumed_seq = info.seq;
            if (restore(k, len, units, in, log_path, &r) == 0) {
                r = HS_CKPT_RESUMED;
            } else {
                clean_units(units, in);
            }
        } else if (s == SC_E_STATE) {
            r = k->slot[0] == HS_SLOT_TORN || k->slot[1] == HS_SLOT_TORN ? HS_CKPT_TORN
                                                                           : HS_CKPT_NONE;
        } else if (s == SC_E_CRC) {
            r = HS_CKPT_CORRUPT;
        } else if (s == SC_E_FORMAT || s == SC_E_ARG) {
            r = HS_CKPT_FORMAT;
        } else {
            r = HS_CKPT_ERROR;
        }
    }
    k->resume = r;
    if (r == HS_CKPT_RESUMED) {
        k->last_seq = k->resumed_seq;
        k->last_stream_s = k->resumed_stream_s;
        fprintf(stderr,
                "host_sim: checkpoint %s: slot 0 %s, slot 1 %s; resuming %d unit(s) from "
                "record %u at %.1f s of stream%s",
                k->path, hs_ckpt_slot_name(k->slot[0]), hs_ckpt_slot_name(k->slot[1]),
                k->units_restored, (unsigned)k->resumed_seq, k->resumed_stream_s,
                log_path != NULL ? "" : "\n");
        if (log_path != NULL) {
            fprintf(stderr, ", skipping the first %ld messages of the log\n", k->skip);
        }
    } else {
        fprintf(stderr,
                "host_sim: checkpoint %s: no usable checkpoint (%s; slot 0 %s, slot 1 %s%s%s): "
                "starting from scratch\n",
                k->path, hs_ckpt_resume_name(r), hs_ckpt_slot_name(k->slot[0]),
                hs_ckpt_slot_name(k->slot[1]), k->detail[0] != 0 ? "; " : "", k->detail);
    }
    return r;
}

/* ------------------------------------------------------------------ saves */

int hs_ckpt_message(hs_ckpt_t *k, const char *channel, const uint8_t *data, int len)
{
    if (k->skip > 0) {
        k->skip--;
        k->skipped++;
        return 1;
    }
    k->delivered++;
    if (keep(&k->last, &k->last_cap, &k->last_len, channel, data, len) != 0) {
        k->last_len = 0; /* the record then fails the log check: a clean restart */
    }
    return 0;
}

static int64_t stream_utime(const hs_units_t *t, double *covered_s, int *any)
{
    int64_t m = 0;
    int i;
    *any = 0;
    *covered_s = 0.0;
    for (i = 0; i < t->n; i++) {
        const hs_unit_t *u = &t->unit[i];
        if (u->imu_msgs > 0) {
            const double d = sch_time_seconds(u->last_utime, u->first_utime);
            m = !*any || u->last_utime > m ? u->last_utime : m;
            *covered_s = d > *covered_s ? d : *covered_s;
            *any = 1;
        }
    }
    return m;
}

int hs_ckpt_save(hs_ckpt_t *k, const hs_units_t *units, const hs_intake_t *in)
{
    ck_head_t h;
    size_t len;
    sc_status_t s = SC_OK;
    sc_store_info_t info;
    int any, i;
    memset(&h, 0, sizeof h);
    h.magic = HS_CKPT_MAGIC;
    h.version = HS_CKPT_VERSION;
    h.head_bytes = (uint32_t)sizeof h;
    h.unit_bytes = (uint32_t)sizeof(hs_unit_t);
    h.ck_bytes = (uint32_t)sc_checkpoint_size();
    h.n_units = units->n;
    h.live = k->live;
    h.msg_crc = k->last_len > 0 ? crc_of(k->last, k->last_len) : 0u;
    /* a resumed run counts the skipped messages as delivered too */
    h.delivered = (int64_t)(k->delivered + k->skipped);
    h.next_utime = k->next_utime;
    h.stream_utime = stream_utime(units, &h.stream_s, &any);
    h.st = in->st;
    h.have_tt_seq = in->have_tt_seq;
    h.last_tt_seq = in->last_tt_seq;
    h.too_many_units = units->too_many_units;
    h.unknown_unit = units->unknown_unit;
    h.bad_config = units->bad_config;
    memcpy(h.refused, units->refused, sizeof h.refused);
    h.n_refused = units->n_refused;
    h.refused_other = units->refused_other;
    h.evicted = units->evicted;
    h.time_jumps = units->time_jumps;
    len = record_bytes(units->n);
    memset(k->rec, 0, len);
    memcpy(k->rec, &h, sizeof h);
    for (i = 0; i < units->n && s == SC_OK; i++) {
        uint8_t *b = k->rec + ALIGN16(sizeof h) + (size_t)i * unit_stride();
        size_t n = 0;
        memcpy(b, &units->unit[i], sizeof(hs_unit_t));
        memset(b + offsetof(hs_unit_t, cal), 0, sizeof(sc_calib_t *)); /* no pointer */
        if (units->unit[i].configured && units->unit[i].cal != NULL) {
            s = sc_checkpoint_save(units->unit[i].cal, b + ALIGN16(sizeof(hs_unit_t)),
                                   sc_checkpoint_size(), &n);
        }
    }
    if (s == SC_OK) {
        s = sc_store_save(&k->cfg, HS_CKPT_TYPE, k->rec, (uint32_t)len);
    }
    if (s == SC_OK && sc_store_find(&k->cfg, HS_CKPT_TYPE, &info) == SC_OK) {
        k->saves++;
        k->last_seq = info.seq;
        k->last_stream_s = h.stream_s;
        return 0;
    }
    if (k->save_failures++ < 5) {
        fprintf(stderr, "host_sim: checkpoint %s: save failed (status %d); the previous one "
                        "stays valid\n",
                k->path, (int)s);
    }
    return -1;
}

void hs_ckpt_after_message(hs_ckpt_t *k, const hs_units_t *units, const hs_intake_t *in)
{
    double covered;
    int any;
    const int64_t now = stream_utime(units, &covered, &any);
    const int64_t every = (int64_t)(k->every_s * 1e6 + 0.5);
    if (!any) {
        return;
    }
    if (!k->have_next) {
        k->next_utime = sch_time_add(now, every);
        k->have_next = 1;
        return;
    }
    if (now >= k->next_utime) {
        k->next_utime = sch_time_next_after(k->next_utime, now, every);
        (void)hs_ckpt_save(k, units, in);
    }
}

/* ----------------------------------------------------------------- output */

void hs_ckpt_report(const hs_ckpt_t *k, FILE *f)
{
    /* the report is valid UTF-8 whatever the directory's name (issue 13) */
    static char path[sizeof k->path], detail[sizeof k->detail];
    (void)sch_utf8_copy(path, sizeof path, k->path);
    (void)sch_utf8_copy(detail, sizeof detail, k->detail);
    fprintf(f, "checkpoint %s: %ld saved every %g s of stream (%ld failed), last record %u "
               "at %.1f s\n",
            path, k->saves, k->every_s, k->save_failures, (unsigned)k->last_seq,
            k->last_stream_s);
    if (k->resume == HS_CKPT_RESUMED) {
        fprintf(f, "resumed from record %u at %.1f s of stream (%d unit(s), %ld messages "
                   "skipped; slots %s/%s)\n",
                (unsigned)k->resumed_seq, k->resumed_stream_s, k->units_restored, k->skipped,
                hs_ckpt_slot_name(k->slot[0]), hs_ckpt_slot_name(k->slot[1]));
    } else if (k->resume != HS_CKPT_OFF) {
        fprintf(f, "resume: no usable checkpoint (%s; slots %s/%s%s%s): started from scratch\n",
                hs_ckpt_resume_name(k->resume), hs_ckpt_slot_name(k->slot[0]),
                hs_ckpt_slot_name(k->slot[1]), detail[0] != 0 ? "; " : "", detail);
    }
}

int hs_ckpt_json_append(const hs_ckpt_t *k, const char *path)
{
    FILE *f = fopen(path, "r+");
    char tail[3];
    long end;
    if (f == NULL) {
        return -1;
    }
    /* hs_json_write ends the document with "\n}\n" */
    if (fseek(f, -3L, SEEK_END) != 0 || (end = ftell(f)) < 0 || fread(tail, 1, 3, f) != 3
        || memcmp(tail, "\n}\n", 3) != 0 || fseek(f, end, SEEK_SET) != 0) {
        fclose(f);
        return -1;
    }
    fputs(",\n  \"checkpoint\": {\"path\": ", f);
    hs_json_str(f, k->path);
    fprintf(f, ", \"every_s\": %.17g, \"saves\": %ld, \"save_failures\": %ld, "
               "\"last_seq\": %u, \"last_stream_s\": %.17g,\n",
            k->every_s, k->saves, k->save_failures, (unsigned)k->last_seq, k->last_stream_s);
    fprintf(f, "                 \"resume\": \"%s\", \"slots\": [\"%s\", \"%s\"], "
               "\"slot_seq\": [%u, %u], \"resumed_seq\": %u, \"resumed_stream_s\": %.17g, "
               "\"units_restored\": %d, \"skipped_messages\": %ld, \"detail\": ",
            hs_ckpt_resume_name(k->resume), hs_ckpt_slot_name(k->slot[0]),
            hs_ckpt_slot_name(k->slot[1]), (unsigned)k->slot_seq[0], (unsigned)k->slot_seq[1],
            (unsigned)(k->resume == HS_CKPT_RESUMED ? k->resumed_seq : 0u),
            k->resume == HS_CKPT_RESUMED ? k->resumed_stream_s : 0.0, k->units_restored,
            k->skipped);
    hs_json_str(f, k->detail);
    fputs("}\n}\n", f);
    return fclose(f) == 0 ? 0 : -1;
}

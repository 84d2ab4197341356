/* test_host_ckpt.c - power loss mid-calibration, end to end through the
 * POSIX port's file-backed storage: host_sim --checkpoint replaying a
 * generator log (two units) is SIGKILLed at random wall times, many times,
 * resumed with --resume each time, and finally run to the end; its result
 * must be the uninterrupted run's (tolerance 1e-9 sigma on every estimate
 * and sigma; measured: 0, the resume is bit-exact). Kills that land inside
 * a save (a slot left torn) are counted. Then damaged checkpoint files:
 * the newest slot cut short in the middle of its programming (resumes from
 * the older one), one or both slots with a flipped byte, a truncated file,
 * garbage, no file, a checkpoint of another log: each detected, reported on
 * stderr and in the JSON "checkpoint", and the run restarts from scratch
 * (the result then equals a fresh run's, bit for bit). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include "ht_util.h"
#include "hs_checkpoint.h"

#define GEN_ARGS "--seed 5 --units 2 --duration 300 --quiet"
#define EVERY "15"
#define TOL_SIGMA 1e-9
#define MAX_KILLS 20

static int g_ready;
static double g_full_s = 1.0;   /* wall time of a whole checkpointed run (measured) */

/* The log, the uninterrupted result and a checkpoint directory of a whole run. */
static void fixture(void)
{
    if (g_ready) {
        return;
    }
    assert_int_equal(ht_sh("%s --log %s " GEN_ARGS, HT_GEN, ht_path("a.lcmlog")), 0);
    assert_int_equal(ht_sh("%s --log %s --seed 6 --units 2 --duration 300 --quiet", HT_GEN,
                           ht_path("b.lcmlog")),
                     0);
    assert_int_equal(ht_sh("%s --log %s --out %s --quiet 2>/dev/null", HT_HOST_SIM,
                           ht_path("a.lcmlog"), ht_path("ref.json")),
                     0);
    assert_int_equal(ht_sh("%s --log %s --out %s --quiet 2>/dev/null", HT_HOST_SIM,
                           ht_path("b.lcmlog"), ht_path("refb.json")),
                     0);
    g_ready = 1;
}

/* Largest |difference| / sigma of the reference, estimates and sigmas, over
 * every parameter of every unit; counters must agree exactly. */
static double compare(const char *a_path, const char *b_path)
{
    ht_result_t a, b;
    double worst = 0.0;
    int i, j;
    assert_int_equal(ht_load_result(a_path, &a), 0);
    assert_int_equal(ht_load_result(b_path, &b), 0);
    assert_int_equal(a.n, b.n);
    for (j = 0; j < a.n; j++) {
        const ht_unit_t *x = &a.unit[j], *y = &b.unit[j];
        assert_int_equal(x->unit_id, y->unit_id);
        assert_int_equal(x->n, y->n);
        assert_int_equal(x->samples, y->samples);
        assert_int_equal(x->lost_samples, y->lost_samples);
        assert_int_equal(x->rejected_samples, y->rejected_samples);
        assert_true(hj_num(hj_get(x->json, "counters"), "cycles", -1) ==
                    hj_num(hj_get(y->json, "counters"), "cycles", -2));
        for (i = 0; i < x->n; i++) {
            const double s = y->p[i].sigma;
            const double de = fabs(x->p[i].estimate - y->p[i].estimate) / s;
            const double ds = fabs(x->p[i].sigma - y->p[i].sigma) / s;
            assert_string_equal(x->p[i].name, y->p[i].name);
            worst = de > worst ? de : worst;
            worst = ds > worst ? ds : worst;
        }
    }
    assert_true(hj_num(a.input, "messages", -1) == hj_num(b.input, "messages", -2));
    ht_free_result(&a);
    ht_free_result(&b);
    return worst;
}

/* The "checkpoint" object of a result. */
static void ck_status(const char *json, char *resume, size_t n, char slots[2][16], double *seq)
{
    ht_result_t r;
    const hj_t *ck, *sl;
    assert_int_equal(ht_load_result(json, &r), 0);
    ck = hj_get(r.doc, "checkpoint");
    assert_non_null(ck);
    assert_non_null(hj_str(ck, "resume"));
    snprintf(resume, n, "%s", hj_str(ck, "resume"));
    sl = hj_get(ck, "slots");
    assert_non_null(sl);
    snprintf(slots[0], 16, "%s", hj_at(sl, 0)->str);
    snprintf(slots[1], 16, "%s", hj_at(sl, 1)->str);
    if (seq != NULL) {
        *seq = hj_num(ck, "resumed_seq", -1);
    }
    ht_free_result(&r);
}

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Starts host_sim on a.lcmlog with the checkpoint in dir; its pid. */
static pid_t spawn(const char *dir, int resume, const char *json, const char *err)
{
    char cmd[2048];
    pid_t pid;
    snprintf(cmd, sizeof cmd,
             "exec %s --log %s --out %s --quiet --checkpoint %s --checkpoint-every " EVERY
             " %s 2>>%s",
             HT_HOST_SIM, ht_path("a.lcmlog"), json, dir, resume ? "--resume" : "", err);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    return pid;
}

static unsigned long g_rng = 20261214ul;

static double uniform(double lo, double hi)
{
    g_rng = g_rng * 6364136223846793005ul + 1442695040888963407ul;
    return lo + (hi - lo) * (double)(g_rng >> 11) / 9007199254740992.0;
}

/* Checkpointing alone changes nothing, and gives the fixture's full store. */
static void test_checkpoint_changes_nothing(void **state)
{
    char resume[32], slots[2][16];
    double t0, t1, z;
    (void)state;
    fixture();
    t0 = wall();
    assert_int_equal(ht_sh("%s --log %s --out %s --quiet --checkpoint %s --checkpoint-every " EVERY
                           " 2>/dev/null",
                           HT_HOST_SIM, ht_path("a.lcmlog"), ht_path("full.json"),
                           ht_path("full")),
                     0);
    t1 = wall();
    g_full_s = t1 - t0;
    z = compare(ht_path("full.json"), ht_path("ref.json"));
    ck_status(ht_path("full.json"), resume, sizeof resume, slots, NULL);
    assert_string_equal(resume, "off");
    printf("    300 s, 2 units, a checkpoint every " EVERY " s of stream (4 fdatasyncs each): "
           "%.2f s wall; max |diff|/sigma vs no checkpoint: %g\n",
           t1 - t0, z);
    assert_true(z == 0.0);
}

/* SIGKILL at random wall times, resume, again and again; then to the end. */
static void test_sigkill_and_resume(void **state)
{
    char dir[400], json[400], err[400], store[400];
    int kills = 0, mid_save = 0, finished = 0, attempt, status, resumes = 0;
    uint32_t seq_max = 0;
    double z;
    char resume[32], slots[2][16];
    char *text;
    (void)state;
    fixture();
    /* ht_path's results are short-lived: copies */
    snprintf(dir, sizeof dir, "%s", ht_path("kill"));
    snprintf(json, sizeof json, "%s", ht_path("kill.json"));
    snprintf(err, sizeof err, "%s", ht_path("kill.err"));
    snprintf(store, sizeof store, "%s", ht_path("kill/" HS_CKPT_FILE));
    for (attempt = 0; attempt < MAX_KILLS && !finished; attempt++) {
        const double delay = attempt == 0 ? uniform(0.15, 0.4) * g_full_s
                                           : uniform(0.02, 0.25) * g_full_s;
        struct timespec ts;
        hs_slot_state_t st[2];
        uint32_t seq[2];
        pid_t pid = spawn(dir, attempt > 0, json, err);
        pid_t w;
        ts.tv_sec = (time_t)delay;
        ts.tv_nsec = (long)((delay - (double)ts.tv_sec) * 1e9);
        nanosleep(&ts, NULL);
        w = waitpid(pid, &status, WNOHANG);
        if (w == pid) {
            assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
            finished = 1; /* done before the kill */
            break;
        }
        kill(pid, SIGKILL);
        assert_int_equal(waitpid(pid, &status, 0), pid);
        if (WIFEXITED(status)) {
            /* it ended between the check above and the kill */
            assert_int_equal(WEXITSTATUS(status), 0);
            finished = 1;
            break;
        }
        assert_true(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
        kills++;
        resumes += attempt > 0;
        if (hs_ckpt_inspect_file(store, st, seq) == 0) {
            const uint32_t hi = seq[0] > seq[1] ? seq[0] : seq[1];
            /* a slot that is not a record (torn, or blank once two records
             * existed): the kill hit a save in the middle */
            const int torn = st[0] == HS_SLOT_TORN || st[1] == HS_SLOT_TORN ||
                             ((st[0] == HS_SLOT_ERASED || st[1] == HS_SLOT_ERASED) && hi >= 2);
            mid_save += torn;
            seq_max = hi > seq_max ? hi : seq_max;
            printf("    kill %2d after %.2f s: slots %s (%u) / %s (%u)%s\n", kills, delay,
                   hs_ckpt_slot_name(st[0]), (unsigned)seq[0], hs_ckpt_slot_name(st[1]),
                   (unsigned)seq[1], torn ? "  <- inside a save" : "");
            assert_true(st[0] != HS_SLOT_CORRUPT && st[1] != HS_SLOT_CORRUPT);
        } else {
            printf("    kill %2d after %.2f s: no checkpoint file yet\n", kills, delay);
        }
    }
    if (!finished) {
        assert_int_equal(ht_sh("%s --log %s --out %s --quiet --checkpoint %s --checkpoint-every " EVERY
                               " --resume 2>>%s",
                               HT_HOST_SIM, ht_path("a.lcmlog"), json, dir, err),
                         0);
    }
    z = compare(json, ht_path("ref.json"));
    ck_status(json, resume, sizeof resume, slots, NULL);
    text = ht_slurp(err, NULL);
    assert_non_null(text);
    printf("    %d SIGKILLs (%d of them inside a save, highest record %u), then resumed to the "
           "end (last start: %s): max |diff|/sigma vs the uninterrupted run %g (tolerance %g)\n",
           kills, mid_save, (unsigned)seq_max, resume, z, TOL_SIGMA);
    assert_true(kills >= 4);
    assert_true(z <= TOL_SIGMA);
    assert_non_null(strstr(text, "resuming 2 unit(s)"));
    assert_null(strstr(text, "corrupt"));
    free(text);
}

/* --- damaged checkpoint files --------------------------------------------- */

static void copy_store(const char *dir)
{
    char full[400];
    snprintf(full, sizeof full, "%s", ht_path("full"));
    assert_int_equal(ht_sh("rm -rf %s && mkdir -p %s && cp %s/" HS_CKPT_FILE " %s/", dir, dir,
                           full, dir),
                     0);
}

/* Overwrites [off, off + n) of the file with byte v (v < 0: flip the bits). */
static void damage(const char *path, long off, long n, int v)
{
    FILE *f = fopen(path, "r+b");
    long i;
    assert_non_null(f);
    for (i = 0; i < n; i++) {
        int c;
        assert_int_equal(fseek(f, off + i, SEEK_SET), 0);
        c = fgetc(f);
        assert_true(c != EOF);
        assert_int_equal(fseek(f, off + i, SEEK_SET), 0);
        fputc(v < 0 ? (c ^ 0xFF) : v, f);
    }
    assert_int_equal(fclose(f), 0);
}

/* Resumes a.lcmlog (or log) from dir; checks what was reported and the result. */
static void resume_and_check(const char *label, const char *dir, const char *log,
                             const char *ref, const char *want_resume, const char *want_msg)
{
    char resume[32], slots[2][16];
    double seq = -1, z;
    char *text;
    char json[400], err[400], txt[400];
    snprintf(json, sizeof json, "%s", ht_path("dmg.json"));
    snprintf(err, sizeof err, "%s", ht_path("dmg.err"));
    snprintf(txt, sizeof txt, "%s", ht_path("dmg.txt"));
    assert_int_equal(ht_sh("%s --log %s --out %s --checkpoint %s --checkpoint-every 100000 "
                           "--checkpoint-no-sync --resume >%s 2>%s",
                           HT_HOST_SIM, log, json, dir, txt, err),
                     0);
    ck_status(json, resume, sizeof resume, slots, &seq);
    z = compare(json, ref);
    text = ht_slurp(err, NULL);
    assert_non_null(text);
    printf("    %-34s -> resume \"%s\" (slots %s/%s%s), max |diff|/sigma vs %s %g\n", label,
           resume, slots[0], slots[1], seq > 0 ? ", from the older record" : "",
           strstr(ref, "refb") != NULL ? "a fresh run" : "the uninterrupted run", z);
    assert_string_equal(resume, want_resume);
    assert_non_null(strstr(text, want_msg));
    assert_true(z <= TOL_SIGMA);
    free(text);
    text = ht_slurp(txt, NULL);
    assert_non_null(text);
    assert_non_null(strstr(text, strcmp(want_resume, "resumed") == 0 ? "resumed from record"
                                                                      : "started from scratch"));
    free(text);
}

static void newest_slot(const char *path, int *slot, uint32_t *seq)
{
    hs_slot_state_t st[2];
    uint32_t s[2];
    assert_int_equal(hs_ckpt_inspect_file(path, st, s), 0);
    assert_int_equal(st[0], HS_SLOT_VALID);
    assert_int_equal(st[1], HS_SLOT_VALID);
    *slot = s[0] > s[1] ? 0 : 1;
    *seq = s[*slot];
}

static void test_damaged_checkpoints(void **state)
{
    const long slot = (long)hs_ckpt_slot_bytes();
    char d[400], f[512], a[400], b[400], ref[400], refb[400];
    int newest;
    uint32_t seq;
    (void)state;
    fixture();
    snprintf(d, sizeof d, "%s", ht_path("dmg"));
    snprintf(a, sizeof a, "%s", ht_path("a.lcmlog"));
    snprintf(b, sizeof b, "%s", ht_path("b.lcmlog"));
    snprintf(ref, sizeof ref, "%s", ht_path("ref.json"));
    snprintf(refb, sizeof refb, "%s", ht_path("refb.json"));
    snprintf(f, sizeof f, "%s/" HS_CKPT_FILE, d);

    /* power cut while the newest record's payload was being programmed:
     * commit word and header never written, the payload's second half blank */
    copy_store(d);
    newest_slot(f, &newest, &seq);
    damage(f, newest * slot, 64, 0xFF);
    damage(f, newest * slot + slot / 8, slot - slot / 8, 0xFF);
    resume_and_check("newest save cut short", d, a, ref,
                     "resumed", "torn");

    /* one byte flipped in the newest payload: CRC, the older one loads */
    copy_store(d);
    damage(f, newest * slot + 1000, 1, -1);
    resume_and_check("newest record, 1 byte flipped", d, a,
                     ref, "resumed", "corrupt");

    /* both payloads damaged */
    copy_store(d);
    damage(f, 0 * slot + 5000, 1, -1);
    damage(f, 1 * slot + 9000, 3, -1);
    resume_and_check("both records, bytes flipped", d, a, ref,
                     "corrupt", "starting from scratch");

    /* truncated file (a file system losing its tail) */
    copy_store(d);
    assert_int_equal(truncate(f, 5000), 0);
    resume_and_check("file truncated to 5000 bytes", d, a, ref,
                     "corrupt", "starting from scratch");

    /* garbage of the right size */
    copy_store(d);
    assert_int_equal(ht_sh("head -c %ld /dev/urandom > %s", 2 * slot, f), 0);
    resume_and_check("random bytes", d, a, ref, "torn",
                     "starting from scratch");

    /* no file at all */
    assert_int_equal(ht_sh("rm -rf %s", d), 0);
    resume_and_check("no checkpoint", d, a, ref, "none",
                     "starting from scratch");

    /* a valid checkpoint of another log (another seed) */
    copy_store(d);
    resume_and_check("checkpoint of another log", d, b, refb,
                     "mismatch", "differs from the record");
}

/* Records the store accepts but host_sim must not: written here through the
 * same store (hs_ckpt_open) with sc_store_save, so their store CRCs are good. */
static void test_refused_records(void **state)
{
    char d[400], a[400], ref[400], err[256];
    hs_ckpt_t k;
    uint8_t *buf;
    uint32_t len = 0;
    uint8_t junk[100];
    (void)state;
    fixture();
    snprintf(d, sizeof d, "%s", ht_path("rec"));
    snprintf(a, sizeof a, "%s", ht_path("a.lcmlog"));
    snprintf(ref, sizeof ref, "%s", ht_path("ref.json"));
    memset(junk, 0x5A, sizeof junk);

    /* records of another type in both slots (e.g. a calibration result) */
    assert_int_equal(ht_sh("rm -rf %s", d), 0);
    assert_int_equal(hs_ckpt_open(&k, d, 60.0, 0, err, sizeof err), 0);
    assert_int_equal(sc_store_save(&k.cfg, SC_STORE_TYPE_RESULT, junk, sizeof junk), SC_OK);
    assert_int_equal(sc_store_save(&k.cfg, SC_STORE_TYPE_RESULT, junk, sizeof junk), SC_OK);
    hs_ckpt_close(&k);
    resume_and_check("records of another type", d, a, ref, "format", "foreign");

    /* our record type, but not our layout (another build or version) */
    assert_int_equal(ht_sh("rm -rf %s", d), 0);
    assert_int_equal(hs_ckpt_open(&k, d, 60.0, 0, err, sizeof err), 0);
    assert_int_equal(sc_store_save(&k.cfg, HS_CKPT_TYPE, junk, sizeof junk), SC_OK);
    hs_ckpt_close(&k);
    resume_and_check("record of another layout", d, a, ref, "format", "starting from scratch");

    /* a good store record whose last unit's library checkpoint is damaged:
     * the library refuses it (its own CRC), every unit starts from scratch */
    copy_store(d);
    assert_int_equal(hs_ckpt_open(&k, d, 60.0, 0, err, sizeof err), 0);
    buf = malloc(k.rec_cap);
    assert_non_null(buf);
    assert_int_equal(sc_store_load(&k.cfg, HS_CKPT_TYPE, buf, (uint32_t)k.rec_cap, &len, NULL),
                     SC_OK);
    buf[len - 64] ^= 0x10;
    assert_int_equal(sc_store_save(&k.cfg, HS_CKPT_TYPE, buf, len), SC_OK);
    assert_int_equal(sc_store_save(&k.cfg, HS_CKPT_TYPE, buf, len), SC_OK); /* both slots */
    free(buf);
    hs_ckpt_close(&k);
    resume_and_check("unit checkpoint refused by the lib", d, a, ref, "corrupt",
                     "the library refused its checkpoint");
}

static void test_bad_command_lines(void **state)
{
    (void)state;
    fixture();
    assert_int_equal(ht_sh("%s --log %s --resume 2>/dev/null", HT_HOST_SIM, ht_path("a.lcmlog")),
                     2);
    assert_int_equal(ht_sh("%s --log %s --checkpoint %s --checkpoint-every 0 2>/dev/null",
                           HT_HOST_SIM, ht_path("a.lcmlog"), ht_path("x")),
                     2);
    /* a checkpoint directory that cannot be created */
    assert_int_equal(ht_sh("%s --log %s --checkpoint /proc/none/x 2>/dev/null", HT_HOST_SIM,
                           ht_path("a.lcmlog")),
                     1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_checkpoint_changes_nothing),
        cmocka_unit_test(test_sigkill_and_resume),
        cmocka_unit_test(test_damaged_checkpoints),
        cmocka_unit_test(test_refused_records),
        cmocka_unit_test(test_bad_command_lines),
    };
    return cmocka_run_group_tests_name("host: checkpoints, SIGKILL and resume", tests, NULL,
                                       NULL);
}

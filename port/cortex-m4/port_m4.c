/*
 * port_m4.c - the Cortex-M4F port (port_m4.h): semihosting, console,
 * SysTick, emulated NOR flash, fault reports.
 */
#include <stdarg.h>
#include <string.h>
#include "port_m4.h"

/* ------------------------------------------------------------ semihosting */

#define SYS_OPEN 0x01
#define SYS_CLOSE 0x02
#define SYS_WRITE0 0x04
#define SYS_WRITE 0x05
#define SYS_READ 0x06
#define SYS_FLEN 0x0C
#define SYS_GET_CMDLINE 0x15
#define SYS_EXIT 0x18
#define SYS_EXIT_EXTENDED 0x20
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

static int semi(int op, void *arg)
{
    register int r0 __asm__("r0") = op;
    register void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

int sc_m4_semi_open(const char *path, int mode)
{
    uint32_t a[3];
    a[0] = (uint32_t)(uintptr_t)path;
    a[1] = (uint32_t)mode;
    a[2] = (uint32_t)strlen(path);
    return semi(SYS_OPEN, a);
}

int sc_m4_semi_close(int fd)
{
    uint32_t a[1];
    a[0] = (uint32_t)fd;
    return semi(SYS_CLOSE, a) == 0 ? 0 : -1;
}

long sc_m4_semi_read(int fd, void *buf, uint32_t len)
{
    uint32_t a[3];
    int left;
    a[0] = (uint32_t)fd;
    a[1] = (uint32_t)(uintptr_t)buf;
    a[2] = len;
    left = semi(SYS_READ, a); /* bytes NOT read */
    if (left < 0 || (uint32_t)left > len) {
        return -1;
    }
    return (long)(len - (uint32_t)left);
}

int sc_m4_semi_write(int fd, const void *buf, uint32_t len)
{
    uint32_t a[3];
    a[0] = (uint32_t)fd;
    a[1] = (uint32_t)(uintptr_t)buf;
    a[2] = len;
    return semi(SYS_WRITE, a) == 0 ? 0 : -1;
}

long sc_m4_semi_flen(int fd)
{
    uint32_t a[1];
    a[0] = (uint32_t)fd;
    return (long)semi(SYS_FLEN, a);
}

int sc_m4_semi_cmdline(char *buf, uint32_t cap)
{
    uint32_t a[2];
    if (cap == 0u) {
        return -1;
    }
    a[0] = (uint32_t)(uintptr_t)buf;
    a[1] = cap;
    if (semi(SYS_GET_CMDLINE, a) != 0) {
        buf[0] = '\0';
        return -1;
    }
    buf[a[1] < cap ? a[1] : cap - 1u] = '\0';
    return 0;
}

void sc_m4_exit(int status)
{
    uint32_t a[2];
    sc_m4_flush();
    a[0] = ADP_STOPPED_APPLICATION_EXIT;
    a[1] = (uint32_t)status;
    (void)semi(SYS_EXIT_EXTENDED, a);
    /* a host without the extension: plain exit (status 0 or 1) */
    (void)semi(SYS_EXIT, (void *)(uintptr_t)(status == 0 ? ADP_STOPPED_APPLICATION_EXIT : 0x20023u));
    for (;;) {
    }
}

/* ---------------------------------------------------------------- console */

static char line[256];
static uint32_t line_len;

void sc_m4_flush(void)
{
    if (line_len > 0u) {
        line[line_len] = '\0';
        (void)semi(SYS_WRITE0, line);
        line_len = 0;
    }
}

static void put_char(char c)
{
    line[line_len++] = c;
    if (c == '\n' || line_len >= sizeof line - 1u) {
        sc_m4_flush();
    }
}

static void put_str(const char *s, int width, int left)
{
    int n = (int)strlen(s);
    while (!left && width > n) {
        put_char(' ');
        width--;
    }
    while (*s != '\0') {
        put_char(*s++);
    }
    while (left && width > n) {
        put_char(' ');
        width--;
    }
}

static void put_uint(unsigned long long v, unsigned base, int upper, int neg, int width,
                     int left, int zero)
{
    char buf[24];
    const char *digits = upper ? "0123456789ABCDEF" : "0123456789abcdef";
    int n = 0, len;
    do {
        buf[n++] = digits[v % base];
        v /= base;
    } while (v != 0u);
    len = n + (neg ? 1 : 0);
    if (neg && zero) {
        put_char('-');
    }
    while (!left && width > len) {
        put_char(zero ? '0' : ' ');
        width--;
    }
    if (neg && !zero) {
        put_char('-');
    }
    while (n > 0) {
        put_char(buf[--n]);
    }
    while (left && width > len) {
        put_char(' ');
        width--;
    }
}

void sc_m4_printf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    while (*fmt != '\0') {
        int width = 0, left = 0, zero = 0, lng = 0;
        if (*fmt != '%') {
            put_char(*fmt++);
            continue;
        }
        fmt++;
        for (;; fmt++) {
            if (*fmt == '-') {
                left = 1;
            } else if (*fmt == '0') {
                zero = 1;
            } else {
                break;
            }
        }
        while (*fmt >= '0' && *fmt <= '9') {
            width = width * 10 + (*fmt++ - '0');
        }
        while (*fmt == 'l') {
            lng++;
            fmt++;
        }
        switch (*fmt) {
        case 'd':
        case 'i': {
            long long v = lng >= 2 ? va_arg(ap, long long) : lng == 1 ? va_arg(ap, long) : va_arg(ap, int);
            put_uint(v < 0 ? 0ull - (unsigned long long)v : (unsigned long long)v, 10, 0, v < 0,
                     width, left, zero);
            break;
        }
        case 'u':
        case 'x':
        case 'X': {
            unsigned long long v = lng >= 2   ? va_arg(ap, unsigned long long)
                                   : lng == 1 ? va_arg(ap, unsigned long)
                                              : va_arg(ap, unsigned);
            put_uint(v, *fmt == 'u' ? 10u : 16u, *fmt == 'X', 0, width, left, zero);
            break;
        }
        case 'p':
            put_uint((unsigned long long)(uintptr_t)va_arg(ap, void *), 16, 0, 0, 8, 0, 1);
            break;
        case 's': {
            const char *s = va_arg(ap, const char *);
            put_str(s != NULL ? s : "(null)", width, left);
            break;
        }
        case 'c':
            put_char((char)va_arg(ap, int));
            break;
        case '%':
            put_char('%');
            break;
        default:
            put_char('?');
            break;
        }
        if (*fmt != '\0') {
            fmt++;
        }
    }
    va_end(ap);
}

char *sc_m4_fmt_real(char *buf, size_t cap, float v, int sig)
{
    char tmp[32];
    uint32_t m;
    int e = 0, i, n = 0;
    float a;
    if (cap < 16u) {
        if (cap > 0u) {
            buf[0] = '\0';
        }
        return buf;
    }
    if (sig < 1) {
        sig = 1;
    } else if (sig > 9) {
        sig = 9;
    }
    if (v != v) {
        strcpy(buf, "nan");
        return buf;
    }
    if (v < 0.0f) {
        tmp[n++] = '-';
        a = -v;
    } else {
        a = v;
    }
    if (a > 3.4e38f) {
        strcpy(tmp + n, "inf");
        strcpy(buf, tmp);
        return buf;
    }
    if (a == 0.0f) {
        m = 0;
    } else {
        float lim = 1.0f;
        for (i = 1; i < sig; i++) {
            lim *= 10.0f;
        }
        /* scale into [10^(sig-1), 10^sig) */
        while (a >= lim * 10.0f) {
            a /= 10.0f;
            e++;
        }
        while (a < lim) {
            a *= 10.0f;
            e--;
        }
        m = (uint32_t)(a + 0.5f);
        if ((float)m >= lim * 10.0f) {
            m /= 10u;
            e++;
        }
        e += sig - 1;
    }
    {
        char d[12];
        int k = 0;
        do {
            d[k++] = (char)('0' + m % 10u);
            m /= 10u;
        } while (k < sig);
        tmp[n++] = d[--k];
        if (sig > 1) {
            tmp[n++] = '.';
            while (k > 0) {
                tmp[n++] = d[--k];
            }
        }
    }
    tmp[n++] = 'e';
    tmp[n++] = e < 0 ? '-' : '+';
    if (e < 0) {
        e = -e;
    }
    tmp[n++] = (char)('0' + e / 10);
    tmp[n++] = (char)('0' + e % 10);
    tmp[n] = '\0';
    strcpy(buf, tmp);
    return buf;
}

/* sc_port_log: one line on the semihosting console. */
void sc_port_log(const char *s)
{
    if (s != NULL) {
        sc_m4_printf("%s\n", s);
    }
}

/* ---------------------------------------------------------------- SysTick */

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_RELOAD 0x00FFFFFFu

static volatile uint32_t systick_wraps;

void SysTick_Handler(void);
void SysTick_Handler(void)
{
    systick_wraps++;
}

void sc_m4_systick_start(int irq)
{
    SYST_CSR = 0;
    SYST_RVR = SYST_RELOAD;
    SYST_CVR = 0; /* any write clears it: reloads at the next tick */
    systick_wraps = 0;
    SYST_CSR = irq ? 7u : 5u; /* ENABLE | CLKSOURCE = processor (| TICKINT) */
}

uint64_t sc_m4_ticks(void)
{
    uint32_t w, v;
    do {
        w = systick_wraps;
        v = SYST_CVR;
    } while (w != systick_wraps);
    return ((uint64_t)w << 24) + (uint64_t)(SYST_RELOAD - v);
}

int64_t sc_port_time_us(void)
{
    return (int64_t)(sc_m4_ticks() / (SC_M4_CPU_HZ / 1000000u));
}

/* ----------------------------------------------------------- flash (RAM) */

extern uint8_t __storage_start__[], __storage_end__[];

static int pow2(uint32_t x)
{
    return x != 0u && (x & (x - 1u)) == 0u;
}

int sc_m4_flash_init(sc_m4_flash_t *f, const sc_port_storage_geom_t *geom, int erase_all)
{
    const uint32_t region = (uint32_t)(__storage_end__ - __storage_start__);
    if (f == NULL || geom == NULL || geom->size == 0u || geom->size > region
        || !pow2(geom->erase_size) || !pow2(geom->prog_size) || geom->prog_size > SC_STORE_CHUNK
        || geom->size % geom->erase_size != 0u) {
        return SC_PORT_E_RANGE;
    }
    memset(f, 0, sizeof *f);
    f->mem = __storage_start__;
    f->geom = *geom;
    f->cut_after = -1;
    if (erase_all) {
        memset(f->mem, 0xFF, geom->size);
    }
    return SC_PORT_OK;
}

void sc_m4_flash_revive(sc_m4_flash_t *f)
{
    f->dead = 0;
    f->cut_after = -1;
}

static int flash_range(const sc_m4_flash_t *f, uint32_t addr, uint32_t len)
{
    return f != NULL && f->mem != NULL && len > 0u && addr < f->geom.size
           && len <= f->geom.size - addr;
}

/* One byte write; 0, or -1 when the power fails right here. */
static int flash_byte(sc_m4_flash_t *f, uint32_t addr, uint8_t v)
{
    if (f->cut_after == 0) {
        f->dead = 1;
        return -1;
    }
    if (f->cut_after > 0) {
        f->cut_after--;
    }
    f->mem[addr] = v;
    return 0;
}

int sc_port_storage_geometry(void *context, sc_port_storage_geom_t *geom)
{
    const sc_m4_flash_t *f = context;
    if (f == NULL || f->mem == NULL || geom == NULL) {
        return SC_PORT_E_RANGE;
    }
    *geom = f->geom;
    return SC_PORT_OK;
}

int sc_port_storage_read(void *context, uint32_t addr, void *buf, uint32_t len)
{
    sc_m4_flash_t *f = context;
    if (buf == NULL || !flash_range(f, addr, len)) {
        return SC_PORT_E_RANGE;
    }
    if (f->dead) {
        return SC_PORT_E_IO;
    }
    f->reads++;
    memcpy(buf, f->mem + addr, len);
    return SC_PORT_OK;
}

int sc_port_storage_prog(void *context, uint32_t addr, const void *buf, uint32_t len)
{
    sc_m4_flash_t *f = context;
    const uint8_t *p = buf;
    uint32_t i;
    if (buf == NULL || !flash_range(f, addr, len) || addr % f->geom.prog_size != 0u
        || len % f->geom.prog_size != 0u) {
        return SC_PORT_E_RANGE;
    }
    if (f->dead) {
        return SC_PORT_E_IO;
    }
    f->progs++;
    for (i = 0; i < len; i++) {
        if ((f->mem[addr + i] & p[i]) != p[i]) {
            return SC_PORT_E_NOT_ERASED;
        }
    }
    for (i = 0; i < len; i++) {
        if (flash_byte(f, addr + i, (uint8_t)(f->mem[addr + i] & p[i])) != 0) {
            return SC_PORT_E_IO;
        }
    }
    return SC_PORT_OK;
}

int sc_port_storage_erase(void *context, uint32_t addr, uint32_t len)
{
    sc_m4_flash_t *f = context;
    uint32_t i;
    if (!flash_range(f, addr, len) || addr % f->geom.erase_size != 0u
        || len % f->geom.erase_size != 0u) {
        return SC_PORT_E_RANGE;
    }
    if (f->dead) {
        return SC_PORT_E_IO;
    }
    f->erases++;
    for (i = 0; i < len; i++) {
        if (flash_byte(f, addr + i, 0xFF) != 0) {
            return SC_PORT_E_IO;
        }
    }
    return SC_PORT_OK;
}

/* ----------------------------------------------------------------- faults */

void sc_m4_fault(const char *name, const uint32_t *frame);
void sc_m4_fault(const char *name, const uint32_t *frame)
{
    sc_m4_flush();
    sc_m4_printf("\n*** %s: pc %p lr %p CFSR %p HFSR %p MMFAR %p BFAR %p\n", name,
                 (void *)(uintptr_t)frame[6], (void *)(uintptr_t)frame[5],
                 (void *)(uintptr_t)(*(volatile uint32_t *)0xE000ED28u),
                 (void *)(uintptr_t)(*(volatile uint32_t *)0xE000ED2Cu),
                 (void *)(uintptr_t)(*(volatile uint32_t *)0xE000ED34u),
                 (void *)(uintptr_t)(*(volatile uint32_t *)0xE000ED38u));
    sc_m4_exit(3);
}

/*
 * sim_rng.c - the simulator's own random numbers: xoshiro256** seeded by
 * splitmix64, normal deviates by the Marsaglia polar method. Integer
 * arithmetic only up to the uniform, so a seed gives the same stream on
 * every platform.
 */
#include <math.h>
#include "sim_internal.h"

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

void sc_sim_rng_seed(sc_sim_rng_t *r, uint64_t seed)
{
    uint64_t x = seed;
    int i;
    for (i = 0; i < 4; i++) {
        r->s[i] = splitmix64(&x);
    }
    r->spare = 0.0;
    r->has_spare = 0;
}

uint64_t sc_sim_rng_u64(sc_sim_rng_t *r)
{
    uint64_t *s = r->s;
    const uint64_t result = rotl(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double sc_sim_rng_uniform(sc_sim_rng_t *r)
{
    /* 53 random bits, shifted by half an ulp: strictly inside (0, 1) */
    return ((double)(sc_sim_rng_u64(r) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double sc_sim_rng_gauss(sc_sim_rng_t *r)
{
    double u, v, s, k;
    if (r->has_spare) {
        r->has_spare = 0;
        return r->spare;
    }
    do {
        u = 2.0 * sc_sim_rng_uniform(r) - 1.0;
        v = 2.0 * sc_sim_rng_uniform(r) - 1.0;
        s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    k = sqrt(-2.0 * log(s) / s);
    r->spare = v * k;
    r->has_spare = 1;
    return u * k;
}

uint64_t sim_stream_seed(uint64_t seed, int unit, int purpose)
{
    const uint64_t k1 = UINT64_C(0xD1B54A32D192ED03), k2 = UINT64_C(0x8CB92BA72F3D8DD7);
    uint64_t x = seed;
    uint64_t a = splitmix64(&x);
    x = a ^ (k1 * (uint64_t)(unit + 1));
    a = splitmix64(&x);
    x = a ^ (k2 * (uint64_t)(purpose + 1));
    return splitmix64(&x);
}

/* gt_rng.c -- xoshiro256** with splitmix64 seeding (see gt_rng.h). */
#include <math.h>

#include "gt_rng.h"

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

void gt_rng_seed(gt_rng *r, uint64_t seed)
{
    for (int i = 0; i < 4; i++) r->s[i] = splitmix64(&seed);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t gt_rng_next(gt_rng *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

uint64_t gt_rng_below(gt_rng *r, uint64_t n)
{
    if (n <= 1) return 0;
    int bits = 0;
    for (uint64_t m = n - 1; m; m >>= 1) bits++;
    for (;;) {
        uint64_t x = gt_rng_next(r) >> (64 - bits);
        if (x < n) return x;
    }
}

double gt_rng_uniform(gt_rng *r) { return (double)(gt_rng_next(r) >> 11) * 0x1.0p-53; }

double gt_rng_normal(gt_rng *r)
{
    for (;;) {
        double u = 2 * gt_rng_uniform(r) - 1, v = 2 * gt_rng_uniform(r) - 1;
        double s = u * u + v * v;
        if (s > 0 && s < 1) return u * sqrt(-2 * log(s) / s);
    }
}

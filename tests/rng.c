/* rng.c -- what lib/gt_rng promises: xoshiro256** exactly as published
 * (checked against the reference outputs, not against itself), splitmix64
 * seeding, a sequence fixed by its seed and by its 32-byte state, uniform and
 * normal deviates with the right moments, and exact bounded integers.
 *
 * Statistical checks use 10^6 draws and a tolerance of 5 standard errors (the
 * error of the sample statistic itself, stated at each check): a correct
 * generator fails one of them with probability below 10^-5, a biased one of
 * that size fails it for sure.  Seeds are fixed, so the run is repeatable. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "gt_rng.h"
#include "tap.h"

#define NDRAW 1000000

/* Published outputs of xoshiro256** from the state {1, 2, 3, 4}, produced
 * with the reference implementation (Blackman and Vigna, prng.di.unimi.it);
 * the same vector is in the tests of Rust's rand_xoshiro.  The first one by
 * hand: result = rotl(s[1] * 5, 7) * 9 = rotl(10, 7) * 9 = 1280 * 9 = 11520. */
static const uint64_t ref_1234[10] = {
    11520u, 0u, 1509978240u, 1215971899390074240u, 1216172134540287360u,
    607988272756665600u, 16172922978634559625u, 8476171486693032832u,
    10595114339597558777u, 2904607092377533576u};

/* Published first outputs of splitmix64 from 0 (Vigna's splitmix64.c): what
 * gt_rng_seed(r, 0) must put into the state. */
static const uint64_t ref_splitmix0[4] = {0xe220a8397b1dcdafu, 0x6e789e6aa1b965f4u,
                                          0x06c45d188009454fu, 0xf88bb8a8724c81ecu};

static void test_reference(void)
{
    gt_rng r = {{1, 2, 3, 4}};
    uint64_t first = gt_rng_next(&r);
    ok(first == 11520u, "xoshiro256** from state {1,2,3,4}: first output 11520 (got %llu)",
       (unsigned long long)first);
    int same = 1;
    for (int i = 1; i < 10; i++) same &= gt_rng_next(&r) == ref_1234[i];
    ok(same, "xoshiro256** from state {1,2,3,4}: outputs 2..10 equal the published ones");

    gt_rng_seed(&r, 0);
    ok(!memcmp(r.s, ref_splitmix0, sizeof r.s), "gt_rng_seed(0) sets the state to splitmix64's first four outputs from 0");
}

static void test_reproducible(void)
{
    gt_rng a, b, c;
    gt_rng_seed(&a, 12345);
    gt_rng_seed(&b, 12345);
    gt_rng_seed(&c, 12346);
    int same = 1, differ = 0;
    for (int i = 0; i < 1000; i++) {
        uint64_t x = gt_rng_next(&a), y = gt_rng_next(&b), z = gt_rng_next(&c);
        same &= x == y;
        differ += x != z;
    }
    ok(same, "the same seed gives the same 1000 outputs");
    ok(differ > 990, "seeds 12345 and 12346 give different outputs (%d of 1000 differ)", differ);

    /* the state alone determines what follows (what a checkpoint relies on),
     * for the normal deviates too (no cached second value) */
    gt_rng saved = a;
    double n1[50], n2[50];
    for (int i = 0; i < 50; i++) n1[i] = gt_rng_normal(&a);
    for (int i = 0; i < 50; i++) n2[i] = gt_rng_normal(&saved);
    ok(!memcmp(n1, n2, sizeof n1), "a copied state continues with the same normal deviates");
}

static void test_uniform(void)
{
    gt_rng r;
    gt_rng_seed(&r, 2024);
    double sum = 0, sum2 = 0, lo = 1, hi = 0;
    for (long i = 0; i < NDRAW; i++) {
        double u = gt_rng_uniform(&r);
        sum += u;
        sum2 += u * u;
        if (u < lo) lo = u;
        if (u > hi) hi = u;
    }
    double mean = sum / NDRAW, var = sum2 / NDRAW - mean * mean;
    /* standard error of the mean sqrt(1/12 / n); of the variance
     * sqrt((mu4 - sigma^4) / n) with mu4 = 1/80, sigma^4 = 1/144 */
    double se_mean = sqrt(1.0 / 12 / NDRAW), se_var = sqrt((1.0 / 80 - 1.0 / 144) / NDRAW);
    ok(lo >= 0 && hi < 1, "uniform draws lie in [0, 1) (min %.3g, max 1 - %.3g)", lo, 1 - hi);
    ok(fabs(mean - 0.5) < 5 * se_mean, "uniform mean %.6f within 5 standard errors (%.2g) of 1/2", mean, se_mean);
    ok(fabs(var - 1.0 / 12) < 5 * se_var, "uniform variance %.6f within 5 standard errors (%.2g) of 1/12", var,
       se_var);
}

static void test_normal(void)
{
    gt_rng r;
    gt_rng_seed(&r, 77);
    double sum = 0, sum2 = 0, sum4 = 0;
    for (long i = 0; i < NDRAW; i++) {
        double x = gt_rng_normal(&r);
        sum += x;
        sum2 += x * x;
        sum4 += x * x * x * x;
    }
    double mean = sum / NDRAW, m2 = sum2 / NDRAW, m4 = sum4 / NDRAW;
    /* standard errors for a unit normal: mean 1/sqrt(n); second moment
     * sqrt((E x^4 - 1) / n) = sqrt(2 / n); fourth sqrt((E x^8 - 9) / n) =
     * sqrt(96 / n) */
    double se_mean = 1 / sqrt(NDRAW), se_var = sqrt(2.0 / NDRAW), se_m4 = sqrt(96.0 / NDRAW);
    ok(fabs(mean) < 5 * se_mean, "normal mean %.5f within 5 standard errors (%.2g) of 0", mean, se_mean);
    ok(fabs(m2 - 1) < 5 * se_var, "normal variance %.5f within 5 standard errors (%.2g) of 1", m2, se_var);
    ok(fabs(m4 - 3) < 5 * se_m4, "normal fourth moment %.4f within 5 standard errors (%.2g) of 3 (Gaussian tails)",
       m4, se_m4);
}

static void test_below(void)
{
    gt_rng r;
    gt_rng_seed(&r, 5);
    ok(gt_rng_below(&r, 0) == 0 && gt_rng_below(&r, 1) == 0, "gt_rng_below(0) and gt_rng_below(1) give 0");

    /* the documented construction: the top bits of the next output */
    gt_rng a = r, b = r;
    int same = 1;
    for (int i = 0; i < 100; i++) same &= gt_rng_below(&a, 2) == gt_rng_next(&b) >> 63;
    ok(same, "gt_rng_below(2) is the top bit of the next output");

    /* n = 7 needs 3 bits and rejects 1 value in 8: chi-square over the 7
     * values, 6 degrees of freedom (mean 6, standard deviation sqrt(12)) */
    long count[7] = {0};
    int inrange = 1;
    for (long i = 0; i < 7 * 100000L; i++) {
        uint64_t k = gt_rng_below(&r, 7);
        if (k >= 7) inrange = 0;
        else count[k]++;
    }
    double chi2 = 0;
    for (int k = 0; k < 7; k++) chi2 += (count[k] - 1e5) * (count[k] - 1e5) / 1e5;
    ok(inrange, "gt_rng_below(7) stays below 7");
    ok(chi2 < 6 + 5 * sqrt(12.0), "gt_rng_below(7) is uniform: chi-square %.2f with 6 degrees of freedom", chi2);

    /* a bound near 2^64 whose width rejects a quarter: values stay below n
     * and their mean is n/2 within 5 standard errors (n / sqrt(12 N)) */
    uint64_t n = 3 * ((uint64_t)1 << 62);
    double sum = 0;
    inrange = 1;
    for (long i = 0; i < NDRAW; i++) {
        uint64_t k = gt_rng_below(&r, n);
        if (k >= n) inrange = 0;
        sum += (double)k / (double)n;
    }
    double mean = sum / NDRAW, se = 1 / sqrt(12.0 * NDRAW);
    ok(inrange && fabs(mean - 0.5) < 5 * se, "gt_rng_below(3 * 2^62): in range, mean %.5f n within 5 standard errors of n/2",
       mean);
}

int main(void)
{
    test_reference();
    test_reproducible();
    test_uniform();
    test_normal();
    test_below();
    return done();
}

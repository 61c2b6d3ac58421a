/* gt_rng.h -- the random numbers of granular: xoshiro256** (Blackman and
 * Vigna), seeded through splitmix64.  Small (32 bytes of state, written
 * verbatim into checkpoints so a resumed run draws the same numbers), fast,
 * and the same on every machine, so a seed recorded in a stream's scene
 * reproduces the stream.  Not for cryptography. */
#ifndef GT_RNG_H
#define GT_RNG_H

#include <stdint.h>

#define GT_RNG_NAME "xoshiro256**" /* recorded in scenes next to the seed */

typedef struct {
    uint64_t s[4];
} gt_rng;

/* Seed from one 64-bit number (any value, 0 included). */
void gt_rng_seed(gt_rng *r, uint64_t seed);
/* Next 64 random bits. */
uint64_t gt_rng_next(gt_rng *r);
/* Uniform integer in [0, n), exactly (no modulo bias): the top bits of
 * gt_rng_next masked to the width of n - 1, redrawn when >= n (fewer than 2
 * draws on average).  n = 0 or 1 gives 0 and draws nothing. */
uint64_t gt_rng_below(gt_rng *r, uint64_t n);
/* Uniform double in [0, 1), 53 random bits. */
double gt_rng_uniform(gt_rng *r);
/* Standard normal deviate (polar Box-Muller; no cached second value, so the
 * state alone determines the sequence). */
double gt_rng_normal(gt_rng *r);

#endif

/* encoding_error.c -- what a lossy encoding does to the paper's observables.
 *
 *   encoding_error REFERENCE TEST
 *
 * Both streams hold the same trajectory (TEST re-encoded from the lossless
 * REFERENCE, e.g. by gframe cat --encoding).  For each, compute the in-plane
 * temperature T_g = <vx^2 + vy^2>, the diffusion coefficient D (least-squares
 * slope of the horizontal MSD over lags 0.2-1 s, MSD = 4 D t, all time
 * origins), and the pair-distance histogram behind g(r) (bins of sigma/50 out
 * to 5 sigma, minimum image).  Print the relative changes TEST vs REFERENCE.
 * The analysis is deliberately plain (direct sums): it must be obviously
 * right, not fast.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gframe.h"

#define NBINS 250

typedef struct {
    double tg, D;
    double hist[NBINS];
    double dt;
    size_t frames;
} observables;

static void die(const char *what, int rc)
{
    fprintf(stderr, "encoding_error: %s: %s\n", what, gf_strerror(rc));
    exit(1);
}

static void measure(const char *path, observables *o)
{
    gf_reader *r;
    const char *paths[] = {path};
    int rc = gf_reader_open(&r, paths, 1);
    if (rc) die(path, rc);
    double L, sigma;
    if (gf_scene_get_double(gf_reader_scene(r), "L", &L) || gf_scene_get_double(gf_reader_scene(r), "sigma", &sigma))
        die("scene lacks L or sigma", GF_EFORMAT);
    size_t cap = 0, nf = 0;
    double *pos = NULL, *times = NULL;
    uint32_t n = 0;
    double sumv2 = 0, cnt = 0;
    memset(o, 0, sizeof *o);
    double w = sigma / 50;
    gf_frame f;
    while ((rc = gf_reader_next_frame(r, &f)) == GF_OK) {
        n = f.n;
        if (nf == cap) {
            cap = cap ? 2 * cap : 256;
            pos = realloc(pos, cap * 2 * n * sizeof *pos);
            times = realloc(times, cap * sizeof *times);
        }
        times[nf] = f.time;
        const double *x = f.data[GF_POS], *v = f.data[GF_VEL];
        for (uint32_t i = 0; i < n; i++) {
            pos[(nf * n + i) * 2] = x[3 * i];
            pos[(nf * n + i) * 2 + 1] = x[3 * i + 1];
            sumv2 += v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1];
            cnt++;
        }
        for (uint32_t i = 0; i < n; i++)
            for (uint32_t j = i + 1; j < n; j++) {
                double dx = x[3 * i] - x[3 * j], dy = x[3 * i + 1] - x[3 * j + 1];
                dx -= L * nearbyint(dx / L);
                dy -= L * nearbyint(dy / L);
                double d = sqrt(dx * dx + dy * dy);
                size_t b = (size_t)(d / w);
                if (b < NBINS) o->hist[b] += 2;
            }
        nf++;
    }
    if (rc != GF_END) die(path, rc);
    gf_reader_close(r);
    o->tg = sumv2 / cnt;
    o->frames = nf;
    o->dt = nf > 1 ? (times[nf - 1] - times[0]) / (double)(nf - 1) : 0;
    double stt = 0, stm = 0;
    for (size_t lag = 1; lag < nf; lag++) {
        double t = (double)lag * o->dt;
        if (t < 0.2 - 1e-9 || t > 1.0 + 1e-9) continue;
        double s = 0;
        size_t k = 0;
        for (size_t t0 = 0; t0 + lag < nf; t0++)
            for (uint32_t i = 0; i < n; i++) {
                const double *a = &pos[(t0 * n + i) * 2], *b = &pos[((t0 + lag) * n + i) * 2];
                s += (b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]);
                k++;
            }
        stt += t * t;
        stm += t * s / (double)k;
    }
    o->D = stm / stt / 4;
    free(pos);
    free(times);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: encoding_error REFERENCE TEST\n");
        return 2;
    }
    observables a, b;
    measure(argv[1], &a);
    measure(argv[2], &b);
    if (a.frames != b.frames) die("the streams hold different frame counts", GF_EFORMAT);
    double maxrel = 0, sumdiff = 0, sum = 0;
    int moved = 0;
    for (int i = 50; i < NBINS; i++) { /* r >= sigma: where g(r) lives */
        double d = fabs(a.hist[i] - b.hist[i]);
        if (d > 0) moved++;
        if (a.hist[i] > 0 && d / a.hist[i] > maxrel) maxrel = d / a.hist[i];
        sumdiff += d;
        sum += a.hist[i];
    }
    printf("frames %zu, every %.4g s: T_g %.9g cm^2/s^2, D %.9g cm^2/s\n", a.frames, a.dt, a.tg, a.D);
    printf("relative change: T_g %.2e  D %.2e  g(r): %d of %d bins changed, largest %.2e, L1 %.2e\n",
           fabs(b.tg - a.tg) / a.tg, fabs(b.D - a.D) / fabs(a.D), moved, NBINS - 50, maxrel, sumdiff / sum);
    return 0;
}

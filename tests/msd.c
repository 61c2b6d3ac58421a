/* msd.c -- msd and fitdiff on synthetic random walks with a known D,
 * written here with libgframe, against values computed here:
 *  - per frame, each grain steps by a Gaussian of variance 2 D dt per
 *    component in a box of side L = 2 cm, far smaller than the walk, so every
 *    grain crosses the periodic boundary many times; positions unwrapped;
 *  - the FFT mode against this file's own O(T^2) sum, and against --direct,
 *    to a relative 1e-12 at every lag (both are exact sums; the FFT's
 *    rounding is eps log2(n) var(path) / MSD(lag), about 1e-13 here); the
 *    standard error against a two-pass sd over grains; the samples exactly;
 *    the per-grain table against the per-grain sums;
 *  - D from msd | fitdiff within 4 of its standard errors, and the error
 *    itself right: over 12 seeds, sum ((D_k - D) / err_k)^2 against the
 *    chi-square distribution with 12 degrees of freedom;
 *  - --stream: at lags below 16 frames it uses every origin, so it equals
 *    the full method to rounding; beyond, origins on a grid of spacing s
 *    (lag/15 <= s <= lag/8).  For a Gaussian walk the variance of
 *    (stream - full) is known exactly (Isserlis: cov(d_t^2, d_u^2) =
 *    2 sigma^4 (lag - |t - u|)_+^2), and the difference must stay within 5
 *    of its sd at every lag;
 *  - the default quant encoding changes the MSD by at most
 *    2 sqrt(2) q sqrt(MSD) + 2 q^2 (each coordinate off by q/2 at most);
 *  - --ensemble: the mean and sd / sqrt(R) of the single-realisation MSDs;
 *  - refusals: a window of one frame, unequal spacing, too little memory.
 * Runs the programs in GRANULAR_BIN (default build/bin). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "gframe.h"
#include "tap.h"

static char bin[4096], dir[4096];

/* ---- running the tools ------------------------------------------------ */

/* Run a shell command in the temporary directory; its exit status (-1 when
 * killed).  stderr goes to dir/err unless the command redirects it. */
__attribute__((format(printf, 1, 2))) static int sh(const char *fmt, ...)
{
    char cmd[8192], full[sizeof cmd + sizeof dir + 64];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    snprintf(full, sizeof full, "cd '%s' && { %s ; } 2> err", dir, cmd);
    int st = system(full);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char *slurp(const char *name)
{
    char path[8192];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "r");
    if (!f) return strdup("");
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    size_t k = fread(s, 1, (size_t)n, f);
    s[k] = 0;
    fclose(f);
    return s;
}

static int err_has(const char *what)
{
    char *e = slurp("err");
    int r = strstr(e, what) != NULL;
    if (!r) diag("stderr was: %s", e);
    free(e);
    return r;
}

/* A table: data rows of numbers; '#' lines kept for header look-ups. */
typedef struct {
    int rows, cols;
    double *v;
    char *text;
} table;

static double at(const table *t, int r, int c) { return t->v[(size_t)r * t->cols + c]; }

static table load(const char *name)
{
    table t = {0};
    t.text = slurp(name);
    char *copy = strdup(t.text), *save = NULL;
    size_t cap = 0, n = 0;
    for (char *line = strtok_r(copy, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        if (line[0] == '#') continue;
        int c = 0;
        char *p = line, *end;
        for (;;) {
            double v = strtod(p, &end);
            if (end == p) break;
            if (n == cap) {
                cap = cap ? 2 * cap : 1024;
                t.v = realloc(t.v, cap * sizeof *t.v);
            }
            t.v[n++] = v;
            c++;
            p = end;
        }
        if (t.rows == 0) t.cols = c;
        t.rows++;
    }
    free(copy);
    return t;
}

static void unload(table *t)
{
    free(t->v);
    free(t->text);
}

/* The value of a "# key: value" header line, NAN when absent. */
static double header(const table *t, const char *key)
{
    char pat[256];
    snprintf(pat, sizeof pat, "\n# %s: ", key);
    const char *p = strstr(t->text, pat);
    return p ? strtod(p + strlen(pat), NULL) : NAN;
}

/* ---- random walks ------------------------------------------------------ */

typedef struct {
    int N;
    long T;
    double D, dt, L, t0;
    unsigned long seed;
    double *x; /* T x N x 2, unwrapped */
} walk;

static walk make_walk(int N, long T, double D, double dt, double L, unsigned long seed)
{
    walk w = {N, T, D, dt, L, 1.5, seed, malloc((size_t)T * N * 2 * sizeof(double))};
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, seed);
    double s = sqrt(2 * D * dt);
    for (int i = 0; i < N; i++) {
        w.x[2 * i] = L * gsl_rng_uniform(r);
        w.x[2 * i + 1] = L * gsl_rng_uniform(r);
    }
    for (long t = 1; t < T; t++)
        for (int i = 0; i < 2 * N; i++) w.x[(size_t)t * N * 2 + i] = w.x[(size_t)(t - 1) * N * 2 + i] + gsl_ran_gaussian_ziggurat(r, s);
    gsl_rng_free(r);
    return w;
}

/* Frame k at time times[k] (or t0 + k dt), frames [k0, k1), positions (and
 * velocities unless pos_only) with encoding enc; scene L, n, every, and
 * dt_scene as "dt" when > 0. */
static void write_walk_opt(const walk *w, const char *name, long k0, long k1, const double *times, int enc,
                           double dt_scene)
{
    char path[8192];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f) {
        perror(path);
        exit(1);
    }
    gf_scene *s = gf_scene_new();
    gf_scene_set_double(s, "L", w->L);
    gf_scene_set_double(s, "n", w->N);
    gf_scene_set_double(s, "every", w->dt);
    gf_scene_set_double(s, "D-true", w->D);
    if (dt_scene > 0) gf_scene_set_double(s, "dt", dt_scene);
    gf_write_opts o;
    gf_write_opts_default(&o);
    for (int k = 0; k < GF_NFIELDS; k++) o.encoding[k] = enc;
    gf_writer *wr;
    if (gf_writer_open(&wr, fileno(f), name, s, &o)) {
        fprintf(stderr, "cannot write %s\n", path);
        exit(1);
    }
    double *pos = malloc((size_t)w->N * 3 * sizeof(double)), *vel = malloc((size_t)w->N * 3 * sizeof(double));
    for (long t = k0; t < k1; t++) {
        const double *xy = w->x + (size_t)t * w->N * 2;
        for (int i = 0; i < w->N; i++) {
            pos[3 * i] = xy[2 * i];
            pos[3 * i + 1] = xy[2 * i + 1];
            pos[3 * i + 2] = 0.22;
            vel[3 * i] = sin((double)(t + i)), vel[3 * i + 1] = cos((double)(t * i)), vel[3 * i + 2] = 0;
        }
        gf_frame fr = {.time = times ? times[t] : w->t0 + (double)t * w->dt, .step = (uint64_t)t, .n = (uint32_t)w->N,
                       .fields = GF_FIELD_BIT(GF_POS) | GF_FIELD_BIT(GF_VEL)};
        fr.data[GF_POS] = pos;
        fr.data[GF_VEL] = vel;
        if (gf_writer_put_frame(wr, &fr)) {
            fprintf(stderr, "cannot write a frame of %s\n", path);
            exit(1);
        }
    }
    if (gf_writer_close(wr)) exit(1);
    fclose(f);
    gf_scene_free(s);
    free(pos);
    free(vel);
}

static void write_walk(const walk *w, const char *name, int enc) { write_walk_opt(w, name, 0, w->T, NULL, enc, 0); }

/* Per-grain MSD by the definition: g[i * M + m - 1]. */
static double *direct_msd(const walk *w, long M)
{
    double *g = calloc((size_t)w->N * M, sizeof *g);
    size_t per = (size_t)w->N * 2;
    for (int i = 0; i < w->N; i++)
        for (long m = 1; m <= M; m++) {
            double s = 0;
            for (long t = 0; t + m < w->T; t++) {
                const double *a = w->x + t * per + 2 * i, *b = w->x + (t + m) * per + 2 * i;
                double dx = b[0] - a[0], dy = b[1] - a[1];
                s += dx * dx + dy * dy;
            }
            g[(size_t)i * M + m - 1] = s / (double)(w->T - m);
        }
    return g;
}

static double rel(double a, double b) { return fabs(a - b) / fmax(fabs(b), 1e-300); }

/* ---- the checks --------------------------------------------------------- */

static void check_exact(const walk *A)
{
    long M = (A->T - 1) / 2;
    double *g = direct_msd(A, M);
    int N = A->N;
    ok(sh("%s/msd --per-grain A.pg A.gfr > A.fft", bin) == 0, "msd A.gfr (fft) runs");
    ok(sh("%s/msd --direct --per-grain A.pgd A.gfr > A.direct", bin) == 0, "msd --direct A.gfr runs");
    table f = load("A.fft"), d = load("A.direct"), pg = load("A.pg"), pgd = load("A.pgd");
    /* each grain's path variance <|r - mean r|^2>: the scale of the FFT's
     * rounding for that grain (no averaging over grains shrinks it) */
    double *V = calloc((size_t)N, sizeof *V);
    for (int i = 0; i < N; i++) {
        double mx = 0, my = 0;
        for (long t = 0; t < A->T; t++) mx += A->x[(size_t)t * N * 2 + 2 * i], my += A->x[(size_t)t * N * 2 + 2 * i + 1];
        mx /= A->T, my /= A->T;
        for (long t = 0; t < A->T; t++)
            V[i] += pow(A->x[(size_t)t * N * 2 + 2 * i] - mx, 2) + pow(A->x[(size_t)t * N * 2 + 2 * i + 1] - my, 2);
        V[i] /= A->T;
    }
    ok(f.rows == M && f.cols == 4, "fft: %ld rows (lags 1..(T-1)/2) of 4 columns, got %d x %d", M, f.rows, f.cols);
    ok(d.rows == M, "direct: %ld rows", M);
    ok(header(&f, "grains") == N && header(&f, "frames") == A->T && header(&f, "realisations") == 1 &&
           rel(header(&f, "dt"), A->dt) < 1e-12,
       "summary lines: grains %d, frames %ld, dt %g, realisations 1", N, A->T, A->dt);
    double e_msd = 0, e_dir = 0, e_fd = 0, e_err = 0, e_lag = 0, e_pg = 0, e_pgd = 0, e_pgmean = 0;
    int smp = 1;
    for (long m = 1; m <= M && m <= f.rows && m <= d.rows; m++) {
        double mean = 0, ss = 0;
        for (int i = 0; i < N; i++) mean += g[(size_t)i * M + m - 1];
        mean /= N;
        for (int i = 0; i < N; i++) ss += pow(g[(size_t)i * M + m - 1] - mean, 2);
        double err = sqrt(ss / (N - 1) / N);
        e_msd = fmax(e_msd, rel(at(&f, (int)m - 1, 1), mean));
        e_dir = fmax(e_dir, rel(at(&d, (int)m - 1, 1), mean));
        e_fd = fmax(e_fd, rel(at(&f, (int)m - 1, 1), at(&d, (int)m - 1, 1)));
        e_err = fmax(e_err, rel(at(&f, (int)m - 1, 2), err));
        e_lag = fmax(e_lag, rel(at(&f, (int)m - 1, 0), (double)m * A->dt));
        smp &= at(&f, (int)m - 1, 3) == (double)N * (double)(A->T - m);
        if (pg.rows >= m && pg.cols == N + 1 && pgd.rows >= m && pgd.cols == N + 1) {
            double pm = 0;
            for (int i = 0; i < N; i++) {
                double gi = g[(size_t)i * M + m - 1];
                e_pgd = fmax(e_pgd, rel(at(&pgd, (int)m - 1, 1 + i), gi));
                e_pg = fmax(e_pg, fabs(at(&pg, (int)m - 1, 1 + i) - gi) / V[i]);
                pm += at(&pg, (int)m - 1, 1 + i);
            }
            e_pgmean = fmax(e_pgmean, rel(pm / N, at(&f, (int)m - 1, 1)));
        }
    }
    ok(e_msd < 1e-12, "fft MSD equals the O(T^2) sum of this test at every lag: max relative difference %.2g", e_msd);
    ok(e_dir < 1e-12, "--direct MSD equals it too: %.2g", e_dir);
    ok(e_fd < 1e-12, "fft and --direct agree to rounding at every lag: %.2g (want < 1e-12)", e_fd);
    ok(e_err < 1e-9, "stderr = sd over grains / sqrt(N), two-pass here: max relative difference %.2g", e_err);
    ok(e_lag < 1e-12, "lags are m dt: %.2g", e_lag);
    ok(smp, "samples are N (T - m) at every lag");
    ok(pg.rows == M && pg.cols == N + 1, "--per-grain table: %ld rows of 1 + %d columns (got %d x %d)", M, N, pg.rows,
       pg.cols);
    ok(e_pgd < 1e-12, "--direct --per-grain values are each grain's MSD: max relative difference %.2g", e_pgd);
    ok(e_pg < 1e-13,
       "fft --per-grain values too, to rounding on the grain's scale: max |diff| / <|r - mean r|^2> = %.2g (want < "
       "1e-13, some eps log2(n))",
       e_pg);
    ok(e_pgmean < 1e-12, "their mean is the MSD column: %.2g", e_pgmean);
    unload(&f), unload(&d), unload(&pg), unload(&pgd);
    free(V);
    free(g);
}

static void check_fit(const walk *A)
{
    /* D over lags 0.1 .. 4 s, the error from the spread between grains */
    ok(sh("%s/fitdiff --from 0.1 --to 4 --per-grain A.pg A.fft > A.fit", bin) == 0, "fitdiff --per-grain runs");
    table t = load("A.fit");
    double D = header(&t, "D"), e = header(&t, "D-stderr"), slope = header(&t, "slope");
    ok(fabs(D - A->D) < 4 * e, "D = %.5g +- %.2g from msd | fitdiff, true %g: within 4 standard errors", D, e, A->D);
    ok(fabs(slope - 1) < 0.05, "log-log slope %.4f is 1 for a random walk", slope);
    ok(t.rows == 1 && t.cols == 9 && at(&t, 0, 0) == D, "one data row of 9 columns, D first");
    unload(&t);
}

/* Over K seeds the scatter of D must match the reported errors. */
static void check_error_scale(void)
{
    enum { K = 12 };
    double chi2 = 0, mean_err = 0, formal = 0, Ds[K];
    int runs = 1;
    for (int k = 0; k < K; k++) {
        walk w = make_walk(32, 801, 0.25, 0.01, 2, 1000 + (unsigned long)k);
        write_walk(&w, "S.gfr", GF_ENC_F64);
        runs &= sh("%s/msd --per-grain S.pg S.gfr | %s/fitdiff --from 0.05 --to 2 --per-grain S.pg > S.fit", bin, bin) == 0;
        table t = load("S.fit");
        double D = header(&t, "D"), e = header(&t, "D-stderr");
        Ds[k] = D;
        chi2 += pow((D - w.D) / e, 2);
        mean_err += e / K;
        formal += header(&t, "D-formal-stderr") / K;
        unload(&t);
        free(w.x);
    }
    double sd = 0, m = 0;
    for (int k = 0; k < K; k++) m += Ds[k] / K;
    for (int k = 0; k < K; k++) sd += pow(Ds[k] - m, 2) / (K - 1);
    sd = sqrt(sd);
    double lo = gsl_cdf_chisq_Pinv(0.001, K), hi = gsl_cdf_chisq_Pinv(0.999, K);
    ok(runs, "msd | fitdiff on %d seeds", K);
    ok(chi2 > lo && chi2 < hi,
       "errors are right: sum ((D_k - D) / err_k)^2 = %.1f over %d seeds, inside the chi-square(%d) 99.8%% range "
       "[%.1f, %.1f]",
       chi2, K, K, lo, hi);
    diag("scatter of D over seeds %.3g, mean reported error (grain spread) %.3g, mean formal WLS error %.3g", sd,
         mean_err, formal);
}

/* Variance of (mean over stream origins - mean over all origins) of d^2 for
 * one component of a Gaussian walk with step variance s2, lag tau, origins
 * 0..T-1-tau (all) or multiples of sp (stream). */
static double var_diff(long T, long tau, long sp, double s2)
{
    long KA = T - tau, KB = (T - 1 - tau) / sp + 1;
    double *w = malloc((size_t)KA * sizeof *w);
    for (long t = 0; t < KA; t++) w[t] = 1.0 / KA - ((t % sp == 0 && t / sp < KB) ? 1.0 / KB : 0);
    double v = 0;
    for (long t = 0; t < KA; t++) {
        double row = 0;
        long lo = t - tau + 1 < 0 ? 0 : t - tau + 1, hi = t + tau - 1 < KA - 1 ? t + tau - 1 : KA - 1;
        for (long u = lo; u <= hi; u++) {
            double ov = (double)(tau - labs(t - u));
            row += w[u] * ov * ov;
        }
        v += w[t] * row;
    }
    free(w);
    return 2 * s2 * s2 * v;
}

static void check_stream(const walk *A)
{
    ok(sh("%s/msd --stream A.gfr > A.stream", bin) == 0, "msd --stream runs");
    ok(sh("cat A.gfr | %s/msd --stream > A.pipe", bin) == 0, "msd --stream reads a pipe");
    table s = load("A.stream"), f = load("A.fft"), p = load("A.pipe");
    long M = (A->T - 1) / 2;
    /* the lags it must give: 1..15, then j 2^l, j = 8..15, up to M */
    long want[256];
    int nw = 0;
    for (int l = 0; l < 40; l++)
        for (int j = l ? 8 : 1; j < 16; j++)
            if (((long)j << l) <= M) want[nw++] = (long)j << l;
    int lags_ok = s.rows == nw, smp_ok = 1;
    double e_small = 0, z_max = 0, ratio_max = 0, ratio_min = INFINITY;
    double s2 = 2 * A->D * A->dt;
    for (int r = 0; lags_ok && r < nw; r++) {
        long tau = want[r];
        lags_ok &= rel(at(&s, r, 0), (double)tau * A->dt) < 1e-12;
        long sp = 1;
        while (tau >= 16 * sp) sp *= 2;
        long origins = (A->T - 1 - tau) / sp + 1;
        smp_ok &= at(&s, r, 3) == (double)A->N * (double)origins;
        double full = at(&f, (int)tau - 1, 1), diff = at(&s, r, 1) - full;
        if (tau < 16) {
            e_small = fmax(e_small, rel(at(&s, r, 1), full));
        } else {
            double sd = sqrt(2 * var_diff(A->T, tau, sp, s2) / A->N);
            z_max = fmax(z_max, fabs(diff) / sd);
            ratio_max = fmax(ratio_max, sd / at(&f, (int)tau - 1, 2));
            ratio_min = fmin(ratio_min, sd / at(&f, (int)tau - 1, 2));
        }
    }
    ok(lags_ok, "stream lags: 1..15, then j 2^l (j = 8..15) up to (T-1)/2: %d lags (got %d)", nw, s.rows);
    ok(smp_ok, "stream samples: N x the origins on each level's grid");
    ok(e_small < 1e-12, "stream equals the full method below 16 frames (every origin): %.2g", e_small);
    ok(z_max < 5,
       "stream within 5 sd of the full method at every longer lag, the sd of the difference from the walk's exact "
       "covariance: max |diff| / sd = %.2f",
       z_max);
    diag("sd(stream - full) / stderr(full) ranges over %.3g .. %.3g at lags >= 16", ratio_min, ratio_max);
    int same = s.rows == p.rows;
    for (int i = 0; same && i < s.rows * s.cols; i++) same &= s.v[i] == p.v[i];
    ok(same, "the same numbers from a pipe as from the file");
    /* levels: 0, and l at frame 2^l <= T - 1; level 0 holds 16 positions and
     * 15 lags, the others 16 positions and 8 lags, each lag a sum and a
     * partial sum: 62 and 48 doubles per grain */
    int levels = 1;
    while (((long)1 << levels) <= A->T - 1) levels++;
    double mem = 8.0 * A->N * (62 + 48.0 * (levels - 1));
    ok(header(&s, "memory") == mem && mem <= 8.0 * A->N * (62 + 48.0 * 61),
       "stream state %.0f bytes: %d levels of 48 doubles per grain, never more than 62 levels (%.0f KB per grain)",
       header(&s, "memory"), levels, 8.0 * (62 + 48.0 * 61) / 1024);
    unload(&s), unload(&f), unload(&p);
}

static void check_inputs(const walk *A)
{
    /* only positions in the stream */
    ok(sh("%s/gframe cat --fields pos -o Apos.gfr A.gfr && %s/msd Apos.gfr > Apos.fft", bin, bin) == 0,
       "msd on a stream of positions only (gframe cat --fields pos)");
    table a = load("A.fft"), b = load("Apos.fft");
    int same = a.rows == b.rows && a.rows > 0;
    for (int i = 0; same && i < a.rows * a.cols; i++) same &= a.v[i] == b.v[i];
    ok(same, "... the same numbers as with velocities in the stream");
    unload(&b);
    /* several files are one trajectory */
    write_walk_opt(A, "A1.gfr", 0, 700, NULL, GF_ENC_F64, 0);
    write_walk_opt(A, "A2.gfr", 700, A->T, NULL, GF_ENC_F64, 0);
    ok(sh("%s/msd A1.gfr A2.gfr > A12.fft", bin) == 0, "msd A1.gfr A2.gfr (one trajectory in two files)");
    b = load("A12.fft");
    same = a.rows == b.rows;
    for (int i = 0; same && i < a.rows * a.cols; i++) same &= a.v[i] == b.v[i];
    ok(same, "... the same numbers as the whole file");
    unload(&a), unload(&b);
    /* a window of one frame, none, two */
    ok(sh("%s/msd --from 2 --to 2.001 A.gfr > /dev/null", bin) == 1 && err_has("1 frame"),
       "a window of 1 frame is refused (exit 1, says so)");
    ok(sh("%s/msd --from 1000 A.gfr > /dev/null", bin) == 1 && err_has("no frames"), "an empty window is refused");
    ok(sh("%s/msd --from 2 --to 2.011 A.gfr > /dev/null", bin) == 1 && err_has("at least 3"),
       "2 frames and the default --max-lag (half the window) are refused");
    ok(sh("%s/msd --from 2 --to 2.011 --max-lag 0.01 A.gfr > w2.txt", bin) == 0, "... with --max-lag dt they give one lag");
    table w2 = load("w2.txt");
    ok(w2.rows == 1 && at(&w2, 0, 3) == A->N, "one row from N grain x origin pairs");
    unload(&w2);
    ok(sh("%s/msd --max-lag 0.001 A.gfr > /dev/null", bin) == 1 && err_has("shorter than the frame interval"),
       "--max-lag below the frame interval is refused");
    ok(sh("%s/msd --max-lag 1000 A.gfr > big.txt", bin) == 0 && err_has("beyond the window"),
       "--max-lag beyond the window: a warning, lags up to T-1");
    table big = load("big.txt");
    ok(big.rows == A->T - 1, "... %ld lags", A->T - 1);
    unload(&big);
    ok(sh("%s/msd --max-memory 0.01 A.gfr > /dev/null", bin) == 1 && err_has("--max-memory"),
       "too little --max-memory: a clear error");
    ok(sh("%s/msd --max-memory 0.01 --stream A.gfr > /dev/null", bin) == 0, "... --stream does not need it");
    ok(sh("%s/msd --direct --stream A.gfr > /dev/null", bin) == 2, "--direct with --stream: usage error (2)");
    ok(sh("%s/msd --ensemble A.gfr > /dev/null", bin) == 2, "--ensemble with one realisation: usage error (2)");
    /* damaged input: the library's message */
    ok(sh("head -c 30000 A.gfr > cut.gfr && %s/msd cut.gfr > /dev/null", bin) == 1 && err_has("record"),
       "a truncated stream is refused with the library's record and offset");
    ok(sh("test ! -e out.txt && %s/msd -o out.txt cut.gfr; test ! -e out.txt && ls | grep -c tmp | grep -qx 0", bin) == 0,
       "... and -o leaves no file behind");
}

static void check_spacing(const walk *A)
{
    double *t = malloc((size_t)A->T * sizeof *t);
    for (long k = 0; k < A->T; k++) t[k] = A->t0 + (double)k * A->dt;
    t[100] += 1e-5 * A->dt;
    write_walk_opt(A, "uneq.gfr", 0, A->T, t, GF_ENC_F64, 0);
    ok(sh("%s/msd uneq.gfr > /dev/null", bin) == 1 && err_has("not equally spaced"),
       "a frame off the grid by 1e-5 of the interval: refused, and says why");
    ok(sh("%s/msd --stream uneq.gfr > /dev/null", bin) == 1 && err_has("not equally spaced"), "... also in --stream");
    t[100] = A->t0 + 100 * A->dt + 1e-8 * A->dt;
    write_walk_opt(A, "jit.gfr", 0, A->T, t, GF_ENC_F64, 0);
    ok(sh("%s/msd jit.gfr > /dev/null", bin) == 0, "1e-8 of the interval off the grid: accepted (tolerance 1e-6)");
    /* gransim's frames: on whole integration steps of 7.1e-7 s, 0.01 s apart
     * as nearly as whole steps allow (intervals of 14084 or 14085 steps) */
    double step = 7.1e-7;
    for (long k = 0; k < A->T; k++) t[k] = (double)llround((0.1 + (double)k * A->dt) / step) * step;
    write_walk_opt(A, "steps.gfr", 0, A->T, t, GF_ENC_F64, 0);
    ok(sh("%s/msd steps.gfr > /dev/null", bin) == 1, "frames on whole steps without the scene's dt: refused");
    write_walk_opt(A, "steps.gfr", 0, A->T, t, GF_ENC_F64, step);
    ok(sh("%s/msd steps.gfr > steps.txt", bin) == 0, "... with the scene's dt (as gransim writes it): accepted");
    table s = load("steps.txt");
    double dt = (t[A->T - 1] - t[0]) / (double)(A->T - 1);
    ok(s.rows > 0 && rel(at(&s, 0, 0), dt) < 1e-12 && header(&s, "dt-deviation") > 1e-5,
       "... lags in units of the mean interval %.9g s, the deviation reported (%.2g)", dt, header(&s, "dt-deviation"));
    unload(&s);
    free(t);
}

static void check_quant(const walk *A)
{
    write_walk(A, "Aq.gfr", GF_ENC_QUANT);
    ok(sh("%s/msd Aq.gfr > Aq.fft", bin) == 0, "msd on the default quant encoding");
    table q = load("Aq.fft"), f = load("A.fft");
    double qu = GF_QUANTUM_POS, worst = 0;
    for (int r = 0; r < q.rows && r < f.rows; r++) {
        double m = at(&f, r, 1), bound = 2 * sqrt(2) * qu * sqrt(m) + 2 * qu * qu + 1e-12 * m;
        worst = fmax(worst, fabs(at(&q, r, 1) - m) / bound);
    }
    ok(q.rows == f.rows && worst <= 1,
       "quant MSD within 2 sqrt(2) q sqrt(MSD) + 2 q^2 of f64 (q = %g cm): worst %.2f of the bound", qu, worst);
    ok(sh("%s/msd --per-grain Aq.pg Aq.gfr | %s/fitdiff --from 0.1 --to 4 --per-grain Aq.pg > Aq.fit", bin, bin) == 0,
       "msd | fitdiff on the quant stream");
    table t = load("Aq.fit");
    double D = header(&t, "D"), e = header(&t, "D-stderr");
    ok(fabs(D - A->D) < 4 * e, "D = %.5g +- %.2g (quant), true %g", D, e, A->D);
    unload(&t), unload(&q), unload(&f);
}

static void check_ensemble(void)
{
    enum { R = 3 };
    walk w[R];
    char names[256] = "";
    for (int k = 0; k < R; k++) {
        char n[32];
        w[k] = make_walk(16, 401, 0.5, 0.01, 2, 77 + (unsigned long)k);
        snprintf(n, sizeof n, "E%d.gfr", k);
        write_walk(&w[k], n, GF_ENC_F64);
        strcat(names, " ");
        strcat(names, n);
    }
    int run = 1;
    table single[R];
    for (int k = 0; k < R; k++) {
        run &= sh("%s/msd E%d.gfr > E%d.txt", bin, k, k) == 0;
        char n[32];
        snprintf(n, sizeof n, "E%d.txt", k);
        single[k] = load(n);
    }
    run &= sh("%s/msd --ensemble%s > E.txt", bin, names) == 0;
    run &= sh("%s/msd --stream --ensemble%s > Es.txt", bin, names) == 0;
    ok(run, "msd --ensemble on %d realisations (and --stream)", R);
    table e = load("E.txt"), es = load("Es.txt");
    double em = 0, ee = 0;
    int smp = e.rows == single[0].rows;
    for (int r = 0; smp && r < e.rows; r++) {
        double m = 0, ss = 0, n = 0;
        for (int k = 0; k < R; k++) m += at(&single[k], r, 1) / R, n += at(&single[k], r, 3);
        for (int k = 0; k < R; k++) ss += pow(at(&single[k], r, 1) - m, 2);
        em = fmax(em, rel(at(&e, r, 1), m));
        ee = fmax(ee, rel(at(&e, r, 2), sqrt(ss / (R - 1) / R)));
        smp &= at(&e, r, 3) == n;
    }
    ok(em < 1e-12, "ensemble MSD is the mean of the realisations' MSDs: %.2g", em);
    ok(ee < 1e-9, "ensemble stderr is their sd / sqrt(%d): %.2g", R, ee);
    ok(smp, "ensemble samples add up");
    ok(header(&e, "realisations") == R && header(&es, "realisations") == R, "# realisations: %d", R);
    /* fitdiff on the realisations' tables: D and its error from their spread */
    ok(sh("%s/fitdiff --from 0.05 --to 1 E0.txt E1.txt E2.txt > Ef.txt", bin) == 0, "fitdiff on 3 realisations");
    double Dk[R], mean = 0, ss = 0;
    for (int k = 0; k < R; k++) {
        sh("%s/fitdiff --from 0.05 --to 1 E%d.txt > Ef%d.txt", bin, k, k);
        char n[32];
        snprintf(n, sizeof n, "Ef%d.txt", k);
        table t = load(n);
        Dk[k] = header(&t, "D");
        mean += Dk[k] / R;
        unload(&t);
    }
    for (int k = 0; k < R; k++) ss += pow(Dk[k] - mean, 2);
    table ef = load("Ef.txt");
    /* each realisation fitted alone uses its own weights: the spread-based
     * error (same weights for all) only matches in size, so compare loosely */
    double eD = header(&ef, "D-stderr"), sdm = sqrt(ss / (R - 1) / R);
    ok(fabs(header(&ef, "D") - 0.5) < 4 * eD && eD > 0.3 * sdm && eD < 3 * sdm,
       "D = %.4g +- %.2g from the realisations' spread (single fits: sd/sqrt(3) = %.2g)", header(&ef, "D"), eD, sdm);
    unload(&ef), unload(&e), unload(&es);
    for (int k = 0; k < R; k++) unload(&single[k]), free(w[k].x);
}

int main(void)
{
    const char *b = getenv("GRANULAR_BIN");
    snprintf(bin, sizeof bin, "%s", b && *b ? b : "build/bin");
    if (bin[0] != '/') {
        char cwd[2000], relp[2000];
        if (!getcwd(cwd, sizeof cwd)) return 1;
        snprintf(relp, sizeof relp, "%.1999s", bin);
        snprintf(bin, sizeof bin, "%s/%s", cwd, relp);
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/msd", bin);
    if (access(path, X_OK)) {
        printf("Bail out! no %s: build with make, or set GRANULAR_BIN\n", path);
        return 1;
    }
    const char *td = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/msd-test.XXXXXX", td && *td ? td : "/tmp");
    if (!mkdtemp(dir)) return 1;

    walk A = make_walk(48, 1601, 0.5, 0.01, 2, 12345);
    /* how often the walkers cross the box's edges (x or y changes cell) */
    long cross = 0;
    for (long t = 1; t < A.T; t++)
        for (int i = 0; i < 2 * A.N; i++)
            cross += floor(A.x[(size_t)t * A.N * 2 + i] / A.L) != floor(A.x[(size_t)(t - 1) * A.N * 2 + i] / A.L);
    ok(cross > 20 * A.N, "the walk crosses the periodic boundary %.0f times per grain", (double)cross / A.N);
    write_walk(&A, "A.gfr", GF_ENC_F64);
    check_exact(&A);
    check_fit(&A);
    check_stream(&A);
    check_inputs(&A);
    check_spacing(&A);
    check_quant(&A);
    check_ensemble();
    check_error_scale();
    free(A.x);
    sh("rm -f *.gfr *.txt *.pg *.pgd *.fft *.direct *.stream *.pipe *.fit err");
    rmdir(dir);
    return done();
}

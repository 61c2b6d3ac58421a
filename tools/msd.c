/* msd -- horizontal mean-square displacement of a granular trajectory.
 *
 *   MSD(tau) = < |r_i(t0 + tau) - r_i(t0)|^2 >,  r = (x, y) unwrapped,
 *
 * averaged over every grain i and every time origin t0 of the window, at
 * every lag tau = m dt (dt the frame interval, m = 1 .. M) up to --max-lag
 * (default half the window).  doc/model.md, "Observables"; the paper fits
 * MSD = 4 D t to it (fitdiff).
 *
 * Three ways to the same numbers:
 *  - fft (default): per grain, MSD(m) = S1(m) - 2 S2(m)/(T-m) with S2 the
 *    autocorrelation sum by FFT (GSL's mixed-radix real transforms, zero
 *    padded to n >= T + M so nothing wraps round), S1 by the running sum of
 *    squares: Kneller's and Calandrini's algorithm (nMoldyn; MDAnalysis's
 *    EinsteinMSD with fft=True), O(T log T) per grain.  The series is
 *    centred on its mean first (the MSD does not change) so that rounding
 *    scales with the spread of the path, not with where the box is;
 *  - direct (--direct): the plain O(T M) double sum, kept to check the FFT;
 *  - stream (--stream): bounded memory for runs of any length, a
 *    multiple-tau scheme that keeps exact positions at log-spaced past times
 *    (Ramirez, Sinha, Mani and Vaughan, J. Chem. Phys. 133, 154103 (2010),
 *    with p = 16 points per level and factor m = 2, but decimating instead
 *    of block-averaging, which would bias the MSD by up to b/(3 tau) = 4 %):
 *    level 0 holds the last 16 frames and gives lags 1..15 from every
 *    origin, exactly as the full method; level l >= 1 holds the last 16
 *    frames whose index is a multiple of 2^l and gives lags j 2^l, j = 8..15,
 *    from the origins that are multiples of 2^l.  Unbiased at every lag; the
 *    only difference from the full method is the thinner set of origins at
 *    lags >= 16 frames (spacing at most lag/8): for a random walk its sd is
 *    4-10 % of the full method's error bar (tests/msd.c computes it exactly).
 *
 * Error bars: one realisation, the spread between grains (sd over grains of
 * each grain's time-origin average, over sqrt(N)); --ensemble, the spread
 * between realisations (sd / sqrt(R)).  Neighbouring lags share origins, and
 * interacting grains are not independent: a rough error, not a covariance.
 *
 * Known limits: the full modes hold T x N x 2 doubles (--max-memory guards
 * it); frames must be equally spaced (relative 1e-6, or one integration step
 * when the scene gives gransim's dt, since gransim stamps frames with whole
 * steps).  Things that belong in lib/ one day: the text output open/close
 * pair (as in gframe.c) and the frame-spacing check.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_halfcomplex.h>
#include <gsl/gsl_fft_real.h>

#include "gframe.h"
#include "gtool.h"

static const gt_param params[] = {
    {"output", GT_STR, "-", "", "output text file", 'o'},
    GT_WINDOW_PARAMS,
    {"max-lag", GT_NUM, NULL, "s", "largest lag (default: half the window)", 0},
    {"direct", GT_FLAG, NULL, "", "direct O(T^2) sum instead of the FFT (for checking)", 0},
    {"stream", GT_FLAG, NULL, "", "bounded memory: log-spaced lags by a multiple-tau scheme", 0},
    {"ensemble", GT_FLAG, NULL, "", "each argument (or comma-joined file group) is one realisation", 0},
    GT_MIXED_PARAM,
    {"per-grain", GT_STR, NULL, "", "also write each grain's MSD at every lag to this file", 0},
    {"vacf", GT_FLAG, NULL, "", "the velocity autocorrelation <v(t0).v(t0+tau)> of the horizontal velocity instead, from lag 0, with half its running integral (the Green-Kubo D)", 0},
    {"max-memory", GT_NUM, "4096", "MB", "refuse to hold more positions than this (full modes)", 0},
    {NULL}};

static const gt_tool tool = {
    "msd", "[OPTION...] [FILE...]",
    "Horizontal mean-square displacement of the unwrapped positions, averaged over grains and time origins, at every "
    "lag up to --max-lag (FFT method; --direct, --stream). Columns: lag, MSD, its standard error, samples (grain x "
    "origin pairs). Files are one trajectory; with --ensemble each argument is one realisation.",
    params, 0};

enum { MODE_FFT, MODE_DIRECT, MODE_STREAM };

#define SP_P 16              /* multiple-tau: points per level */
#define SP_HALF (SP_P / 2)   /* first j of levels >= 1 (factor m = 2) */
#define SP_MAXLEV 62         /* levels: lags up to 15 * 2^61 frames */
#define SP_FLUSH 4096        /* frames between partial-sum flushes */
#define SPACING_REL 1e-6     /* equal spacing: relative tolerance */
#define GB (1024.0 * 1024.0 * 1024.0)

/* What one realisation gives. */
typedef struct {
    uint32_t n;        /* grains */
    long T;            /* frames in the window */
    double dt;         /* mean frame interval */
    double t0, t1;     /* first and last frame times */
    double maxdev;     /* max |interval - first interval| / first interval */
    long nlag;         /* lags computed */
    long *lag;         /* lag in frames, increasing */
    double *mean;      /* grain-averaged MSD */
    double *m2;        /* sum of squared deviations of per-grain MSDs (Welford) */
    double *samples;   /* grain x origin pairs */
    double *grain;     /* nlag x n per-grain MSD, or NULL */
    double bytes;      /* memory held for positions / correlator state */
    gf_scene *scene;   /* of the trajectory */
} result;

typedef struct {
    int mode;
    int have_maxlag;
    double maxlag;     /* s */
    int per_grain;
    int vacf;          /* velocities' autocorrelation instead of the MSD */
    double max_bytes;
} config;

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p) gt_die("out of memory (%zu bytes)", n);
    return p;
}

static void *xcalloc(size_t n, size_t size)
{
    void *p = calloc(n ? n : 1, size ? size : 1);
    if (!p) gt_die("out of memory (%zu x %zu bytes)", n, size);
    return p;
}

/* ---- frame spacing --------------------------------------------------------- */

/* Frames must be equally spaced: each interval equal to the first within a
 * relative 1e-6, or within one integration step when the scene names it
 * (gransim's key dt, far below the interval).  gransim writes frames a
 * whole number of steps apart, so its intervals are equal; streams cut and
 * joined by other programs may differ by a step. */
typedef struct {
    long T;
    double t0, prev, first, tol, dtsim, maxdev;
    const char *name;
} spacing;

static void spacing_init(spacing *s, const gf_scene *scene, const char *name)
{
    memset(s, 0, sizeof *s);
    s->name = name;
    double v;
    s->dtsim = gf_scene_get_double(scene, "dt", &v) == GF_OK && v > 0 ? v : 0;
}

static void spacing_add(spacing *s, double t)
{
    if (s->T == 0) {
        s->t0 = t;
    } else {
        double d = t - s->prev;
        if (s->T == 1) {
            if (!(d > 0)) gt_die("%s: two frames at t = %.17g s: the MSD needs increasing times", s->name, t);
            s->first = d;
            s->tol = SPACING_REL * d + (s->dtsim > 0 && s->dtsim <= 0.01 * d ? s->dtsim * (1 + 1e-6) : 0);
        } else {
            double dev = fabs(d - s->first);
            if (!(dev <= s->tol))
                gt_die("%s: frames are not equally spaced: the interval ending at t = %.17g s is %.17g s, the first "
                       "was %.17g s (msd needs equal intervals within a relative %g%s); cut or thin the stream with "
                       "gframe cat --from/--to/--every",
                       s->name, t, d, s->first, SPACING_REL,
                       s->tol > SPACING_REL * s->first ? ", or one integration step dt of the scene" : "");
            if (dev / s->first > s->maxdev) s->maxdev = dev / s->first;
        }
    }
    s->prev = t;
    s->T++;
}

static double spacing_dt(const spacing *s) { return s->T > 1 ? (s->prev - s->t0) / (double)(s->T - 1) : NAN; }

/* The interval the run named its frames by (gt_window: --every 0.01 is
 * stored 0.0100004 s apart at the paper's dt), times the window's stride;
 * the stored interval dt when the stream does not say. */
static double named_interval(const gt_window *w, double dt)
{
    return w->named && w->interval > 0 ? w->interval * (double)w->every : dt;
}

/* Lags wanted, in frames, for T frames at interval dt, named nominal apart:
 * --max-lag 1.5 takes the lag named 1.5 s, like a window's bound. */
static long lag_limit(const config *c, long T, double dt, double nominal, const char *name)
{
    if (T < 2) gt_die("%s: the window holds %ld frame%s: the MSD needs at least 2 frames", name, T, T == 1 ? "" : "s");
    long M;
    if (c->have_maxlag) {
        double m = floor(c->maxlag / nominal * (1 + 1e-9));
        if (m < 1)
            gt_die("%s: --max-lag %g s is shorter than the frame interval %.9g s: no lag to compute", name, c->maxlag,
                   dt);
        if (m > (double)(T - 1)) {
            gt_warn("%s: --max-lag %g s is beyond the window (%ld frames, %.9g s): lags up to %.9g s", name, c->maxlag,
                    T, (double)(T - 1) * dt, (double)(T - 1) * dt);
            m = (double)(T - 1);
        }
        M = (long)m;
    } else {
        M = (T - 1) / 2;
        if (M < 1)
            gt_die("%s: the window holds %ld frames: the default --max-lag (half the window) needs at least 3", name,
                   T);
    }
    return M;
}

/* ---- reading --------------------------------------------------------------- */

static gf_reader *open_group(const gt_group *g, gt_window *win, const gt_opts *o, int field)
{
    gf_reader *r = gt_open_inputs(g->paths, g->n);
    gf_reader_want(r, GF_FIELD_BIT(field)); /* one field only: never inflate the others */
    gt_window_init(win, o);
    return r;
}

static const char *group_name(const gt_group *g) { return strcmp(g->paths[0], "-") ? g->paths[0] : "(stdin)"; }

/* The field of every frame: present, finite, positions within bounds
 * (gt_frame_use), and grains to average over. */
static void need_field(gf_reader *r, const gf_frame *f, int field, const char *name)
{
    gt_frame_use(r, f, GF_FIELD_BIT(field));
    if (f->n == 0) gt_die("%s: the stream holds no grains", name);
}

/* ---- per-grain results into the grain average ------------------------------ */

static void result_alloc(result *res, long nlag, int per_grain)
{
    res->nlag = nlag;
    res->lag = xcalloc((size_t)nlag, sizeof *res->lag);
    res->mean = xcalloc((size_t)nlag, sizeof *res->mean);
    res->m2 = xcalloc((size_t)nlag, sizeof *res->m2);
    res->samples = xcalloc((size_t)nlag, sizeof *res->samples);
    res->grain = per_grain ? xcalloc((size_t)nlag * res->n, sizeof *res->grain) : NULL;
}

/* Add grain i's MSD at every lag (Welford: mean and squared deviations). */
static void add_grain(result *res, uint32_t i, const double *v)
{
    double k = (double)i + 1;
    for (long m = 0; m < res->nlag; m++) {
        double d = v[m] - res->mean[m];
        res->mean[m] += d / k;
        res->m2[m] += d * (v[m] - res->mean[m]);
    }
    if (res->grain)
        for (long m = 0; m < res->nlag; m++) res->grain[(size_t)m * res->n + i] = v[m];
}

/* ---- full modes: FFT and direct -------------------------------------------- */

/* Smallest n >= lo with no prime factor but 2, 3 and 5 (GSL's fast radices). */
static size_t fft_size(size_t lo)
{
    for (size_t n = lo;; n++) {
        size_t k = n;
        while (k % 2 == 0) k /= 2;
        while (k % 3 == 0) k /= 3;
        while (k % 5 == 0) k /= 5;
        if (k == 1) return n;
    }
}

typedef struct {
    size_t n;
    gsl_fft_real_wavetable *rw;
    gsl_fft_halfcomplex_wavetable *hw;
    gsl_fft_real_workspace *work;
    double *a, *b, *sq;
} fft_plan;

static void fft_plan_init(fft_plan *p, long T, long M)
{
    p->n = fft_size((size_t)(T + M));
    p->rw = gsl_fft_real_wavetable_alloc(p->n);
    p->hw = gsl_fft_halfcomplex_wavetable_alloc(p->n);
    p->work = gsl_fft_real_workspace_alloc(p->n);
    if (!p->rw || !p->hw || !p->work) gt_die("out of memory (FFT of length %zu)", p->n);
    p->a = xmalloc(p->n * sizeof(double));
    p->b = xmalloc(p->n * sizeof(double));
    p->sq = xmalloc((size_t)T * sizeof(double));
}

static void fft_plan_free(fft_plan *p)
{
    gsl_fft_real_wavetable_free(p->rw);
    gsl_fft_halfcomplex_wavetable_free(p->hw);
    gsl_fft_real_workspace_free(p->work);
    free(p->a);
    free(p->b);
    free(p->sq);
}

/* With p->a, p->b holding T values each: p->a[m] = sum_k a_k a_{k+m} + b_k
 * b_{k+m} for m < n - T (zero padding: nothing wraps round), the inverse FFT
 * of |A|^2 + |B|^2. */
static void autocorr_fft(fft_plan *p, long T)
{
    size_t n = p->n;
    memset(p->a + T, 0, (n - (size_t)T) * sizeof(double));
    memset(p->b + T, 0, (n - (size_t)T) * sizeof(double));
    if (gsl_fft_real_transform(p->a, 1, n, p->rw, p->work) || gsl_fft_real_transform(p->b, 1, n, p->rw, p->work))
        gt_die("GSL FFT of length %zu failed", n);
    /* halfcomplex: a[0] real; a[2k-1], a[2k] = Re, Im of k = 1..(n-1)/2;
     * a[n-1] the Nyquist term when n is even */
    p->a[0] = p->a[0] * p->a[0] + p->b[0] * p->b[0];
    size_t k;
    for (k = 1; 2 * k < n; k++) {
        double ar = p->a[2 * k - 1], ai = p->a[2 * k], br = p->b[2 * k - 1], bi = p->b[2 * k];
        p->a[2 * k - 1] = ar * ar + ai * ai + br * br + bi * bi;
        p->a[2 * k] = 0;
    }
    if (n % 2 == 0) p->a[n - 1] = p->a[n - 1] * p->a[n - 1] + p->b[n - 1] * p->b[n - 1];
    if (gsl_fft_halfcomplex_inverse(p->a, 1, n, p->hw, p->work)) gt_die("GSL inverse FFT of length %zu failed", n);
}

/* MSD(m), m = 1..M, of one grain's x[t], y[t] (t < T), into out[m-1]:
 * MSD(m) = S1(m) - 2 S2(m) / (T - m),
 * S1(m) = sum_{k=0}^{T-1-m} (r_k^2 + r_{k+m}^2) / (T - m) by a running sum,
 * S2(m) = sum_k r_k . r_{k+m} = inverse FFT of |X|^2 + |Y|^2. */
static void msd_fft(fft_plan *p, const double *x, const double *y, long T, long M, double *out)
{
    double mx = 0, my = 0;
    for (long t = 0; t < T; t++) mx += x[t], my += y[t];
    mx /= (double)T;
    my /= (double)T;
    double q = 0;
    for (long t = 0; t < T; t++) {
        double u = x[t] - mx, v = y[t] - my;
        p->a[t] = u;
        p->b[t] = v;
        p->sq[t] = u * u + v * v;
        q += p->sq[t];
    }
    autocorr_fft(p, T);
    q *= 2;
    for (long m = 1; m <= M; m++) {
        q -= p->sq[m - 1] + p->sq[T - m];
        out[m - 1] = (q - 2 * p->a[m]) / (double)(T - m);
    }
}

/* VACF(m) = sum_k v_k . v_{k+m} / (T - m), m = 0..M, of one grain's
 * velocities vx[t], vy[t], into out[m].  Not centred: the mean velocity is
 * part of the correlation. */
static void vacf_fft(fft_plan *p, const double *vx, const double *vy, long T, long M, double *out)
{
    memcpy(p->a, vx, (size_t)T * sizeof(double));
    memcpy(p->b, vy, (size_t)T * sizeof(double));
    autocorr_fft(p, T);
    for (long m = 0; m <= M; m++) out[m] = p->a[m] / (double)(T - m);
}

static void vacf_direct(const double *vx, const double *vy, long T, long M, double *out)
{
    for (long m = 0; m <= M; m++) {
        double s = 0;
        for (long t = 0; t + m < T; t++) s += vx[t] * vx[t + m] + vy[t] * vy[t + m];
        out[m] = s / (double)(T - m);
    }
}

/* The same by the definition, O(T M). */
static void msd_direct(const double *x, const double *y, long T, long M, double *out)
{
    for (long m = 1; m <= M; m++) {
        double s = 0;
        for (long t = 0; t + m < T; t++) {
            double dx = x[t + m] - x[t], dy = y[t + m] - y[t];
            s += dx * dx + dy * dy;
        }
        out[m - 1] = s / (double)(T - m);
    }
}

static void run_full(const config *c, const gt_group *g, const gt_opts *o, result *res)
{
    const char *name = group_name(g);
    gt_window win;
    int field = c->vacf ? GF_VEL : GF_POS;
    gf_reader *r = open_group(g, &win, o, field);
    res->scene = gf_scene_dup(gf_reader_scene(r));
    if (!res->scene) gt_die("out of memory");
    spacing sp;
    spacing_init(&sp, res->scene, name);
    gt_unwrap wrap; /* positions packed wrapped (before gframe pack refused them): warned of */
    double L;
    gt_unwrap_init(&wrap, !c->vacf && gf_scene_get_double(res->scene, "L", &L) == GF_OK ? L : 0, GT_WRAP_WARN);
    double *xy = NULL; /* frame-major: T x n x 2 (positions, or velocities for --vacf) */
    size_t cap = 0;
    uint32_t n = 0;
    gf_frame f;
    int rc;
    while ((rc = gt_window_next(r, &win, &f)) == GF_OK) {
        need_field(r, &f, field, name);
        if (sp.T == 0) n = f.n;
        if (sp.T == 0 && !c->vacf) gt_box_check(name, res->scene, &f, 0);
        gt_unwrap_frame(&wrap, name, &f, sp.T);
        spacing_add(&sp, f.time);
        size_t T = (size_t)sp.T, per = (size_t)n * 2;
        if (T > cap) {
            double need = (double)T * (double)per * sizeof(double);
            if (need > c->max_bytes)
                gt_die("%s: holding the positions of more than %ld frames x %u grains x 2 doubles needs more than "
                       "--max-memory %.0f MB: use --stream (memory independent of the length), a shorter window "
                       "(--from/--to), or a larger --max-memory",
                       name, sp.T - 1, n, c->max_bytes / (1024.0 * 1024.0));
            size_t nc = cap ? cap * 2 : 1024;
            double most = floor(c->max_bytes / ((double)per * sizeof(double)));
            if ((double)nc > most) nc = (size_t)most;
            if (nc < T) nc = T;
            double *p = realloc(xy, nc * per * sizeof(double));
            if (!p) gt_die("%s: out of memory holding %zu frames x %u grains", name, nc, n);
            xy = p;
            cap = nc;
        }
        double *dst = xy + (T - 1) * per;
        const double *src = f.data[field];
        for (uint32_t i = 0; i < n; i++) dst[2 * i] = src[3 * i], dst[2 * i + 1] = src[3 * i + 1];
    }
    if (rc != GF_END) gt_die_reader(r, rc);
    gt_unwrap_free(&wrap);
    if (sp.T == 0) gt_substrate_only(r, name);
    gf_reader_close(r);
    if (sp.T == 0) gt_die("%s: the window holds no frames", name);
    long T = sp.T;
    res->n = n;
    res->T = T;
    res->dt = spacing_dt(&sp);
    res->t0 = sp.t0;
    res->t1 = sp.prev;
    res->maxdev = sp.maxdev;
    long M = lag_limit(c, T, res->dt, named_interval(&win, res->dt), name);
    res->bytes = (double)T * n * 2 * sizeof(double);
    if (res->bytes > GB)
        gt_warn("note: %s: the positions of %ld frames x %u grains x 2 doubles take %.2f GB (msd --stream needs "
                "about %.1f MB)",
                name, T, n, res->bytes / GB, 48.0 * 8 * n * log2((double)T) / (1024.0 * 1024.0));
    /* the VACF from lag 0 (its value there is T_g), the MSD from lag 1 */
    long first = c->vacf ? 0 : 1, nlag = M - first + 1;
    result_alloc(res, nlag, c->per_grain);
    for (long m = first; m <= M; m++) {
        res->lag[m - first] = m;
        res->samples[m - first] = (double)n * (double)(T - m);
    }
    fft_plan p = {0};
    if (c->mode == MODE_FFT) fft_plan_init(&p, T, M);
    /* gather a few grains at a time: each pass over the frame-major array
     * then uses whole cache lines */
    enum { BLOCK = 8 };
    double *gx = xmalloc((size_t)BLOCK * (size_t)T * sizeof(double));
    double *gy = xmalloc((size_t)BLOCK * (size_t)T * sizeof(double));
    double *out = xmalloc((size_t)nlag * sizeof(double));
    for (uint32_t i0 = 0; i0 < n; i0 += BLOCK) {
        uint32_t nb = n - i0 < BLOCK ? n - i0 : BLOCK;
        for (long t = 0; t < T; t++) {
            const double *s = xy + ((size_t)t * n + i0) * 2;
            for (uint32_t b = 0; b < nb; b++) {
                gx[(size_t)b * T + t] = s[2 * b];
                gy[(size_t)b * T + t] = s[2 * b + 1];
            }
        }
        for (uint32_t b = 0; b < nb; b++) {
            const double *bx = gx + (size_t)b * T, *by = gy + (size_t)b * T;
            if (c->vacf && c->mode == MODE_FFT) vacf_fft(&p, bx, by, T, M, out);
            else if (c->vacf) vacf_direct(bx, by, T, M, out);
            else if (c->mode == MODE_FFT) msd_fft(&p, bx, by, T, M, out);
            else msd_direct(bx, by, T, M, out);
            add_grain(res, i0 + b, out);
        }
    }
    if (c->mode == MODE_FFT) fft_plan_free(&p);
    free(gx);
    free(gy);
    free(out);
    free(xy);
}

/* ---- stream mode: multiple-tau with exact positions ------------------------ */

/* Lags of level l: level 0 j = 1..15 (15 lags), level l >= 1 j 2^l with
 * j = 8..15 (8 lags). */
static int lev_nlags(int l) { return l == 0 ? SP_P - 1 : SP_P - SP_HALF; }
static int lev_jlo(int l) { return l == 0 ? 1 : SP_HALF; }

typedef struct {
    uint32_t n;
    int nlev;
    long maxlag;                  /* frames: no level whose lags all exceed it */
    double *first;                /* positions of frame 0, n x 2 */
    double *ring[SP_MAXLEV];      /* SP_P x n x 2 */
    double *acc[SP_MAXLEV];       /* nlags x n: sums of squared displacements */
    double *part[SP_MAXLEV];      /* the same since the last flush */
    double count[SP_MAXLEV][SP_P]; /* origins per lag */
} stream;

static void stream_new_level(stream *s, const double *cur)
{
    int l = s->nlev++;
    size_t per = (size_t)s->n * 2;
    s->ring[l] = xcalloc(SP_P * per, sizeof(double));
    s->acc[l] = xcalloc((size_t)lev_nlags(l) * s->n, sizeof(double));
    s->part[l] = xcalloc((size_t)lev_nlags(l) * s->n, sizeof(double));
    /* level l holds frames 0, 2^l, 2 2^l, ...; created at frame 2^l */
    memcpy(s->ring[l], s->first, per * sizeof(double));
    if (l > 0) memcpy(s->ring[l] + per, cur, per * sizeof(double));
}

static void stream_flush(stream *s)
{
    for (int l = 0; l < s->nlev; l++) {
        size_t k = (size_t)lev_nlags(l) * s->n;
        for (size_t i = 0; i < k; i++) s->acc[l][i] += s->part[l][i];
        memset(s->part[l], 0, k * sizeof(double));
    }
}

/* Frame t (0-based) with positions cur (n x 2). */
static void stream_add(stream *s, uint64_t t, const double *cur)
{
    size_t per = (size_t)s->n * 2;
    uint32_t n = s->n;
    if (t == 0) {
        s->first = xmalloc(per * sizeof(double));
        memcpy(s->first, cur, per * sizeof(double));
        stream_new_level(s, cur);
        return;
    }
    for (int l = 0; l < s->nlev; l++) {
        if (t & (((uint64_t)1 << l) - 1)) break; /* not a multiple of 2^l */
        uint64_t k = t >> l;                     /* position in level l's sequence */
        double *slot = s->ring[l] + (size_t)(k % SP_P) * per;
        memcpy(slot, cur, per * sizeof(double));
        int jlo = lev_jlo(l);
        for (int j = jlo; j < SP_P && (uint64_t)j <= k; j++) {
            const double *old = s->ring[l] + (size_t)((k - (uint64_t)j) % SP_P) * per;
            double *a = s->part[l] + (size_t)(j - jlo) * n;
            for (uint32_t i = 0; i < n; i++) {
                double dx = cur[2 * i] - old[2 * i], dy = cur[2 * i + 1] - old[2 * i + 1];
                a[i] += dx * dx + dy * dy;
            }
            s->count[l][j - jlo] += 1;
        }
    }
    /* a new level at frame 2^l, when its smallest lag 8 2^l is wanted */
    int l = s->nlev;
    if (l < SP_MAXLEV && t == ((uint64_t)1 << l) && (double)SP_HALF * (double)t <= (double)s->maxlag)
        stream_new_level(s, cur);
    if (t % SP_FLUSH == 0) stream_flush(s);
}

static void run_stream(const config *c, const gt_group *g, const gt_opts *o, result *res)
{
    const char *name = group_name(g);
    gt_window win;
    gf_reader *r = open_group(g, &win, o, GF_POS);
    res->scene = gf_scene_dup(gf_reader_scene(r));
    if (!res->scene) gt_die("out of memory");
    spacing sp;
    spacing_init(&sp, res->scene, name);
    stream s;
    memset(&s, 0, sizeof s);
    s.maxlag = LONG_MAX;
    double *cur = NULL;
    gf_frame f;
    int rc;
    while ((rc = gt_window_next(r, &win, &f)) == GF_OK) {
        need_field(r, &f, GF_POS, name);
        if (sp.T == 0) {
            s.n = f.n;
            cur = xmalloc((size_t)f.n * 2 * sizeof(double));
        }
        spacing_add(&sp, f.time);
        if (sp.T == 2 && c->have_maxlag) {
            /* levels beyond --max-lag are never needed (the first interval
             * stands for dt here: they differ by the spacing tolerance) */
            double m = floor(c->maxlag / sp.first * (1 + 1e-6)) + 1;
            s.maxlag = m < (double)LONG_MAX / 4 ? (long)m : LONG_MAX;
        }
        const double *src = f.data[GF_POS];
        for (uint32_t i = 0; i < s.n; i++) cur[2 * i] = src[3 * i], cur[2 * i + 1] = src[3 * i + 1];
        stream_add(&s, (uint64_t)(sp.T - 1), cur);
    }
    if (rc != GF_END) gt_die_reader(r, rc);
    if (sp.T == 0) gt_substrate_only(r, name);
    gf_reader_close(r);
    if (sp.T == 0) gt_die("%s: the window holds no frames", name);
    stream_flush(&s);
    long T = sp.T;
    uint32_t n = s.n;
    res->n = n;
    res->T = T;
    res->dt = spacing_dt(&sp);
    res->t0 = sp.t0;
    res->t1 = sp.prev;
    res->maxdev = sp.maxdev;
    long M = lag_limit(c, T, res->dt, named_interval(&win, res->dt), name);
    /* the lags computed and wanted */
    long nlag = 0;
    for (int l = 0; l < s.nlev; l++)
        for (int j = lev_jlo(l); j < SP_P; j++)
            if (s.count[l][j - lev_jlo(l)] > 0 && ((long)j << l) <= M) nlag++;
    if (nlag == 0) gt_die("%s: no lag up to --max-lag", name);
    res->bytes = 0;
    for (int l = 0; l < s.nlev; l++)
        res->bytes += (double)(SP_P * 2 + 2 * lev_nlags(l)) * n * sizeof(double);
    result_alloc(res, nlag, c->per_grain);
    double *v = xmalloc((size_t)nlag * sizeof(double));
    long q = 0;
    for (int l = 0; l < s.nlev; l++)
        for (int j = lev_jlo(l); j < SP_P; j++)
            if (s.count[l][j - lev_jlo(l)] > 0 && ((long)j << l) <= M) {
                res->lag[q] = (long)j << l;
                res->samples[q] = (double)n * s.count[l][j - lev_jlo(l)];
                q++;
            }
    for (uint32_t i = 0; i < n; i++) {
        q = 0;
        for (int l = 0; l < s.nlev; l++)
            for (int j = lev_jlo(l); j < SP_P; j++) {
                double cnt = s.count[l][j - lev_jlo(l)];
                if (cnt > 0 && ((long)j << l) <= M) v[q++] = s.acc[l][(size_t)(j - lev_jlo(l)) * n + i] / cnt;
            }
        add_grain(res, i, v);
    }
    free(v);
    free(cur);
    free(s.first);
    for (int l = 0; l < s.nlev; l++) free(s.ring[l]), free(s.acc[l]), free(s.part[l]);
}

/* ---- combining realisations and writing ------------------------------------ */

typedef struct {
    long nlag;
    long *lag;
    double dt;
    double *msd, *err, *samples;
} table;

static void combine(const result *res, int R, int ensemble, table *tb)
{
    long nlag = res[0].nlag;
    double dt = 0;
    for (int k = 0; k < R; k++) {
        if (res[k].nlag < nlag) nlag = res[k].nlag;
        dt += res[k].dt;
    }
    dt /= R;
    for (int k = 1; k < R; k++) {
        double tol = SPACING_REL * dt, v;
        if (gf_scene_get_double(res[k].scene, "dt", &v) == GF_OK && v > 0 && v <= 0.01 * dt) tol += 2 * v;
        if (!(fabs(res[k].dt - res[0].dt) <= tol))
            gt_die("realisations 1 and %d have different frame intervals (%.17g s and %.17g s)", k + 1, res[0].dt,
                   res[k].dt);
    }
    tb->nlag = nlag;
    tb->lag = res[0].lag;
    tb->dt = dt;
    tb->msd = xcalloc((size_t)nlag, sizeof(double));
    tb->err = xcalloc((size_t)nlag, sizeof(double));
    tb->samples = xcalloc((size_t)nlag, sizeof(double));
    for (long m = 0; m < nlag; m++) {
        if (!ensemble) {
            double N = res[0].n;
            tb->msd[m] = res[0].mean[m];
            tb->err[m] = res[0].n > 1 ? sqrt(res[0].m2[m] / (N - 1) / N) : NAN;
            tb->samples[m] = res[0].samples[m];
            continue;
        }
        double mean = 0, m2 = 0, smp = 0;
        for (int k = 0; k < R; k++) {
            double d = res[k].mean[m] - mean;
            mean += d / (k + 1);
            m2 += d * (res[k].mean[m] - mean);
            smp += res[k].samples[m];
        }
        tb->msd[m] = mean;
        tb->err[m] = sqrt(m2 / (R - 1) / R);
        tb->samples[m] = smp;
    }
}

static const char *mode_name(int mode)
{
    return mode == MODE_FFT ? "fft (Kneller-Calandrini: S1 - 2 S2, GSL mixed-radix real FFT, zero padded)"
           : mode == MODE_DIRECT ? "direct (sum over every origin, O(T M))"
                                 : "stream (multiple-tau, exact positions: p = 16 points per level, factor m = 2)";
}

static void summary(FILE *fp, const config *c, const result *res, int R, int ensemble, const table *tb)
{
    if (c->vacf)
        fprintf(fp, "# mode: %s\n", c->mode == MODE_FFT ? "fft (autocorrelation by GSL mixed-radix real FFT, zero padded)"
                                                        : "direct (sum over every origin, O(T M))");
    else
        fprintf(fp, "# mode: %s\n", mode_name(c->mode));
    fprintf(fp, "# grains:");
    int same = 1;
    for (int k = 1; k < R; k++) same &= res[k].n == res[0].n && res[k].T == res[0].T;
    for (int k = 0; k < (same ? 1 : R); k++) fprintf(fp, " %u", res[k].n);
    fprintf(fp, "\n# frames:");
    for (int k = 0; k < (same ? 1 : R); k++) fprintf(fp, " %ld", res[k].T);
    fprintf(fp, "\n# dt: %.17g\n", tb->dt);
    double dev = 0;
    for (int k = 0; k < R; k++) dev = fmax(dev, res[k].maxdev);
    fprintf(fp, "# dt-deviation: %.3g\n", dev);
    fprintf(fp, "# window:");
    for (int k = 0; k < (same ? 1 : R); k++) fprintf(fp, " %.17g %.17g", res[k].t0, res[k].t1);
    fprintf(fp, "\n# max-lag: %.17g\n", tb->nlag ? (double)tb->lag[tb->nlag - 1] * tb->dt : 0);
    fprintf(fp, "# lags: %ld\n", tb->nlag);
    fprintf(fp, "# realisations: %d\n", R);
    if (ensemble)
        fprintf(fp, "# stderr: sd over the %d realisations of their grain-averaged %s / sqrt(%d)\n", R,
                c->vacf ? "VACF" : "MSD", R);
    else if (res[0].n > 1)
        fprintf(fp, "# stderr: sd over the %u grains of each grain's origin-averaged %s / sqrt(%u) (lags and grains "
                    "are correlated: a rough error)\n",
                res[0].n, c->vacf ? "VACF" : "MSD", res[0].n);
    else
        fprintf(fp, "# stderr: nan (one grain: no spread to estimate it from)\n");
    double bytes = 0;
    for (int k = 0; k < R; k++) bytes = fmax(bytes, res[k].bytes);
    fprintf(fp, "# memory: %.0f bytes of %s\n", bytes,
            c->mode == MODE_STREAM ? "correlator state" : c->vacf ? "velocities" : "positions");
}

static void write_per_grain(const char *path, const config *c, const result *res, int R, const table *tb,
                            int argc, char **argv, const gt_ensemble *ens)
{
    gt_output out;
    FILE *fp = gt_text_open(path, &out);
    size_t cols = 0;
    for (int k = 0; k < R; k++) cols += res[k].n;
    size_t len = 16 + cols * 32;
    char *names = xmalloc(len), *p = names;
    p += sprintf(p, "lag[s]");
    for (int k = 0; k < R; k++)
        for (uint32_t i = 0; i < res[k].n; i++) {
            if (R > 1) p += sprintf(p, " msd_r%d_g%u[cm^2]", k, i);
            else p += sprintf(p, " msd_g%u[cm^2]", i);
        }
    gt_ensemble_header(fp, argc, argv, ens, names);
    free(names);
    fprintf(fp, "# per-grain: each grain's MSD averaged over the time origins%s\n",
            R > 1 ? "; columns by realisation, then grain" : "");
    summary(fp, c, res, R, R > 1, tb);
    for (long m = 0; m < tb->nlag; m++) {
        fprintf(fp, "%.17g", (double)tb->lag[m] * tb->dt);
        for (int k = 0; k < R; k++)
            for (uint32_t i = 0; i < res[k].n; i++) fprintf(fp, " %.17g", res[k].grain[(size_t)m * res[k].n + i]);
        fputc('\n', fp);
        if (ferror(fp)) break;
    }
    gt_text_close(fp, &out);
}

int main(int argc, char **argv)
{
    signal(SIGPIPE, SIG_IGN);
    gsl_set_error_handler_off();
    gt_opts o;
    gt_parse(&o, &tool, argc, argv);
    config c = {0};
    int direct = gt_flag(&o, "direct"), strm = gt_flag(&o, "stream"), ensemble = gt_flag(&o, "ensemble");
    if (direct && strm) gt_usage("--direct and --stream exclude each other");
    c.vacf = gt_flag(&o, "vacf");
    if (c.vacf && strm) gt_usage("--vacf works on the whole window: it excludes --stream");
    c.mode = direct ? MODE_DIRECT : strm ? MODE_STREAM : MODE_FFT;
    c.have_maxlag = gt_str(&o, "max-lag") != NULL;
    if (c.have_maxlag) c.maxlag = gt_num(&o, "max-lag", 1e-300, INFINITY);
    c.max_bytes = gt_num(&o, "max-memory", 1e-6, 1e12) * 1024.0 * 1024.0;
    const char *pg = gt_str(&o, "per-grain");
    c.per_grain = pg != NULL;
    {
        gt_window w;
        gt_window_init(&w, &o); /* checks --from/--to now */
    }
    int ng;
    gt_group *groups = gt_groups(o.args, o.nargs, ensemble, &ng);
    if (ensemble && ng < 2) gt_usage("--ensemble needs at least 2 realisations (errors come from their spread)");
    if (gt_flag(&o, "mixed") && !ensemble) gt_usage("--mixed goes with --ensemble");
    gt_ensemble ens;
    gt_ensemble_init(&ens, groups, ng, gt_flag(&o, "mixed"));
    gt_ensemble_open(&ens); /* a mixed ensemble is refused before any frame is read */
    result *res = xcalloc((size_t)ng, sizeof *res);
    for (int k = 0; k < ng; k++) {
        if (c.mode == MODE_STREAM) run_stream(&c, &groups[k], &o, &res[k]);
        else run_full(&c, &groups[k], &o, &res[k]);
        gt_ensemble_add(&ens, k, res[k].scene);
    }
    table tb;
    combine(res, ng, ensemble, &tb);
    if (pg) write_per_grain(pg, &c, res, ng, &tb, argc, argv, &ens);
    gt_output out;
    FILE *fp = gt_text_open(gt_str(&o, "output"), &out);
    /* an ensemble keeps its realisations: each one's grain-averaged MSD and
     * its error between grains, so that fitdiff reading this table alone
     * (msd --ensemble a b c | fitdiff) gets the error of D from their spread,
     * as from one table per realisation */
    int per_real = ensemble && !c.vacf;
    char *cols = xmalloc(128 + (size_t)(per_real ? ng : 0) * 48), *cp = cols;
    cp += sprintf(cp, "%s", c.vacf ? "lag[s] vacf[cm^2/s^2] stderr[cm^2/s^2] samples D-green-kubo[cm^2/s]"
                                   : "lag[s] msd[cm^2] stderr[cm^2] samples");
    for (int k = 0; per_real && k < ng; k++) cp += sprintf(cp, " msd_r%d[cm^2] stderr_r%d[cm^2]", k, k);
    gt_ensemble_header(fp, argc, argv, &ens, cols);
    free(cols);
    summary(fp, &c, res, ng, ensemble, &tb);
    if (c.vacf)
        fprintf(fp, "# vacf: <v(t0) . v(t0 + lag)> of the horizontal velocity; D-green-kubo: half its integral from "
                    "0 to lag (trapezoids), which tends to D where the Einstein law holds\n");
    double gk = 0;
    for (long m = 0; m < tb.nlag; m++) {
        fprintf(fp, "%.17g %.17g %.17g %.17g", (double)tb.lag[m] * tb.dt, tb.msd[m], tb.err[m], tb.samples[m]);
        if (c.vacf) {
            if (m > 0) gk += 0.25 * (tb.msd[m - 1] + tb.msd[m]) * tb.dt;
            fprintf(fp, " %.17g", gk);
        }
        for (int k = 0; per_real && k < ng; k++) {
            double N = res[k].n;
            fprintf(fp, " %.17g %.17g", res[k].mean[m], res[k].n > 1 ? sqrt(res[k].m2[m] / (N - 1) / N) : NAN);
        }
        fputc('\n', fp);
        if (ferror(fp)) break;
    }
    gt_text_close(fp, &out);
    for (int k = 0; k < ng; k++) {
        free(res[k].lag), free(res[k].mean), free(res[k].m2), free(res[k].samples), free(res[k].grain);
        gf_scene_free(res[k].scene);
    }
    free(res);
    free(tb.msd), free(tb.err), free(tb.samples);
    gt_ensemble_free(&ens);
    gt_groups_free(groups, ng);
    gt_opts_free(&o);
    return 0;
}

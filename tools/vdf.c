/* vdf -- granular temperature and velocity distributions of the horizontal
 * components (the paper's section "Granular Temperature and Velocity
 * Distribution Functions", figures 4-8).
 *
 * From the velocities of every grain in every frame of a window it computes
 * T_x = <v_x^2>, T_y = <v_y^2>, T_g = T_x + T_y, and the histograms of
 * c = v_i / v_ci (v_ci = sqrt(T_i)) against the unit Gaussian; with --tails
 * the transform -ln(-ln(P(c)/P(0))) against ln c of figures 7 and 8, with
 * straight-line fits over an intermediate and an outer range.
 *
 * Choices (the man page says the same to the user):
 *  - v_c is known only after the last frame, so the window's horizontal
 *    velocities are kept in memory (16 bytes per grain-frame) and binned in
 *    a second pass; this works on pipes and costs little beside inflating.
 *  - Bins are centred on multiples of the width, so one is centred on c = 0
 *    and gives P(0).  P is normalised over all samples, those beyond the
 *    last bin included; the Gaussian column is the exact bin average, so a
 *    Gaussian input gives P / gauss = 1 with no bin-width bias.
 *  - Frames are correlated in time, so errors come from block averaging:
 *    the window is cut into --blocks consecutive blocks and the spread of
 *    the block values gives the standard error; with --ensemble, from the
 *    spread between realisations instead.  Slopes get a jackknife over the
 *    same blocks or realisations, besides GSL's residual-based error.
 */
#define _DEFAULT_SOURCE /* MADV_HUGEPAGE, MAP_ANONYMOUS */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include <gsl/gsl_fit.h>
#include <gsl/gsl_sf_erf.h>

#include "gframe.h"
#include "gtool.h"

#ifndef M_SQRT1_2
#define M_SQRT1_2 0.70710678118654752440
#endif
#ifndef M_LN2
#define M_LN2 0.69314718055994530942
#endif

static const gt_param params[] = {
    {"output", GT_STR, "-", "", "output text file", 'o'},
    GT_WINDOW_PARAMS,
    {"every", GT_INT, "1", "", "keep every N-th frame of the window", 0},
    {"bin", GT_NUM, "0.1", "", "histogram bin width in c = v_i / v_ci", 0},
    {"range", GT_NUM, "6", "", "largest |c| of a bin centre (rounded down to a multiple of --bin)", 0},
    {"blocks", GT_INT, "20", "", "consecutive blocks of frames for the standard errors (without --ensemble)", 0},
    {"ensemble", GT_FLAG, NULL, "", "each argument (or comma-joined file group) is one realisation", 0},
    GT_MIXED_PARAM,
    {"tails", GT_FLAG, NULL, "", "print the tail transform -ln(-ln(P(c)/P(0))) against ln c and its fits", 0},
    {"mid-from", GT_NUM, "0.5", "", "start of the intermediate fit range in c", 0},
    {"mid-to", GT_NUM, "1.5", "", "end of the intermediate fit range in c", 0},
    {"outer-from", GT_NUM, "1.5", "", "start of the outer fit range in c", 0},
    {"outer-to", GT_NUM, "3.5", "", "end of the outer fit range in c", 0},
    {NULL}};

static const gt_tool tool = {
    "vdf", "[OPTION...] [FILE...]",
    "Granular temperature T_x, T_y, T_g = <v_x^2> + <v_y^2> and the distributions of c = v_i / sqrt(T_i) of the "
    "horizontal velocity components, against the unit Gaussian; with --tails, the transform -ln(-ln(P(c)/P(0))) "
    "against ln c with straight-line fits.  Reads the files given, in order, as one trajectory; no file or '-' "
    "means standard input.",
    params, 0};

/* One block of frames (or one realisation): what the errors are made of. */
typedef struct {
    double n;          /* samples per component */
    double sum2[2];    /* sum of v_x^2, v_y^2 */
    double *count[2];  /* histogram counts per bin, x and y */
    double outside[2]; /* samples beyond the last bin */
    double vc[2];      /* the scale used for c */
} group;

/* The horizontal velocities of one trajectory's window, and the sums of
 * v_x^2 and v_y^2 of each frame (for T and its blocks without another pass). */
typedef struct {
    double *v;       /* vx vy of grain 0, grain 1, ... frame after frame */
    size_t len, cap; /* doubles */
    double *sum2;    /* 2 per frame */
    size_t scap;     /* frames */
    uint64_t frames;
    uint32_t grains;
} velocities;

typedef struct {
    double w; /* bin width */
    long K;   /* bins k = -K..K, centres k w */
    long nb;  /* 2 K + 1 */
} bins;

/* ---- the velocity buffer ------------------------------------------------
 * Big and touched once: with 4 KiB pages the first-touch page faults cost
 * as much as inflating the velocities (measured on a virtual machine), so
 * the buffer is mapped 2 MiB-aligned and the kernel asked for huge pages.
 * Growth doubles: a fresh mapping and one copy. */

#define BIG_ALIGN ((size_t)2 << 20)

static void *big_alloc(size_t bytes)
{
    size_t len = (bytes + BIG_ALIGN - 1) / BIG_ALIGN * BIG_ALIGN;
    char *p = mmap(NULL, len + BIG_ALIGN, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) return NULL;
    size_t lead = (BIG_ALIGN - (uintptr_t)p % BIG_ALIGN) % BIG_ALIGN;
    if (lead) munmap(p, lead);
    if (BIG_ALIGN - lead) munmap(p + lead + len, BIG_ALIGN - lead);
#ifdef MADV_HUGEPAGE
    madvise(p + lead, len, MADV_HUGEPAGE); /* a hint: no error if refused */
#endif
    return p + lead;
}

static void big_free(void *p, size_t bytes)
{
    if (p) munmap(p, (bytes + BIG_ALIGN - 1) / BIG_ALIGN * BIG_ALIGN);
}

/* ---- reading ------------------------------------------------------------ */

static void read_velocities(const gt_opts *o, const gt_group *g, velocities *vel, gf_scene **scene, gt_ensemble *ens,
                            int k)
{
    gt_window win;
    gt_window_init(&win, o);
    gf_reader *r = gt_open_inputs(g->paths, g->n);
    gf_reader_want(r, GF_FIELD_BIT(GF_VEL));
    if (scene && !*scene && !(*scene = gf_scene_dup(gf_reader_scene(r)))) gt_die("out of memory");
    gt_ensemble_add(ens, k, gf_reader_scene(r));
    vel->len = 0; /* the buffers stay for the next realisation */
    vel->frames = 0;
    vel->grains = 0;
    gf_frame f;
    int rc;
    while ((rc = gt_window_next(r, &win, &f)) == GF_OK) {
        gt_frame_use(r, &f, GF_FIELD_BIT(GF_VEL));
        if (vel->frames == 0) vel->grains = f.n;
        size_t need = vel->len + 2 * (size_t)f.n;
        if (need > vel->cap) {
            size_t cap = vel->cap ? vel->cap : BIG_ALIGN / sizeof(double);
            while (cap < need) {
                if (cap > SIZE_MAX / 4 / sizeof(double)) gt_die("out of memory");
                cap *= 2;
            }
            double *p = big_alloc(cap * sizeof(double));
            if (!p) gt_die("out of memory: the window holds more velocities than fit in memory (use --from/--to or --every)");
            if (vel->len) memcpy(p, vel->v, vel->len * sizeof(double));
            big_free(vel->v, vel->cap * sizeof(double));
            vel->v = p;
            vel->cap = cap;
        }
        if (vel->frames == vel->scap) {
            size_t cap = vel->scap ? 2 * vel->scap : 1024;
            double *p = realloc(vel->sum2, 2 * cap * sizeof(double));
            if (!p) gt_die("out of memory");
            vel->sum2 = p;
            vel->scap = cap;
        }
        const double *src = f.data[GF_VEL];
        double *dst = vel->v + vel->len, sx = 0, sy = 0;
        for (uint32_t i = 0; i < f.n; i++) {
            double vx = src[3 * (size_t)i], vy = src[3 * (size_t)i + 1];
            dst[2 * (size_t)i] = vx;
            dst[2 * (size_t)i + 1] = vy;
            sx += vx * vx;
            sy += vy * vy;
        }
        if (!isfinite(sx + sy)) /* a NaN, an infinity or |v| > 1e154 somewhere */
            for (uint32_t i = 0; i < f.n; i++)
                if (!(fabs(dst[2 * (size_t)i]) < 1e150) || !(fabs(dst[2 * (size_t)i + 1]) < 1e150))
                    gt_die("%s: frame at t = %.9g s: grain %u has a non-finite velocity (%g, %g)", g->paths[0],
                           f.time, i, dst[2 * (size_t)i], dst[2 * (size_t)i + 1]);
        vel->sum2[2 * vel->frames] = sx;
        vel->sum2[2 * vel->frames + 1] = sy;
        vel->len = need;
        vel->frames++;
    }
    if (rc != GF_END) gt_die_reader(r, rc);
    if (vel->frames == 0) gt_substrate_only(r, g->paths[0]);
    gf_reader_close(r);
    if (vel->frames == 0) {
        if (win.have_from || win.have_to) gt_die("%s: no frames in the window --from/--to", g->paths[0]);
        gt_die("%s: no frames", g->paths[0]);
    }
    if (vel->grains == 0) gt_die("%s: the frames hold no grains", g->paths[0]);
}

/* ---- accumulating ------------------------------------------------------- */

static void group_init(group *gr, const bins *b)
{
    memset(gr, 0, sizeof *gr);
    for (int c = 0; c < 2; c++)
        if (!(gr->count[c] = calloc((size_t)b->nb, sizeof(double)))) gt_die("out of memory");
}

static void group_free(group *gr)
{
    free(gr->count[0]);
    free(gr->count[1]);
}

/* Sums of v_x^2 and v_y^2 over frames [f0, f1), from the per-frame sums
 * (which also keep the rounding small). */
static void sum_squares(const velocities *vel, uint64_t f0, uint64_t f1, double sum2[2])
{
    sum2[0] = sum2[1] = 0;
    for (uint64_t f = f0; f < f1; f++) {
        sum2[0] += vel->sum2[2 * f];
        sum2[1] += vel->sum2[2 * f + 1];
    }
}

/* Bin frames [f0, f1) into gr with the scales vc[2]. */
static void histogram(const velocities *vel, uint64_t f0, uint64_t f1, const double vc[2], const bins *b, group *gr)
{
    size_t per = 2 * (size_t)vel->grains;
    const double *v = vel->v + f0 * per, *end = vel->v + f1 * per;
    double s[2] = {1 / (vc[0] * b->w), 1 / (vc[1] * b->w)};
    double off = (double)b->K + 0.5, top = (double)b->nb;
    /* Bin k holds c / w in [k - 1/2, k + 1/2), that is u = c / w + K + 1/2
     * in [i, i + 1) with i = k + K: truncation is the floor for u >= 0. */
    for (; v < end; v += 2)
        for (int c = 0; c < 2; c++) {
            double u = v[c] * s[c] + off;
            if (u >= 0 && u < top) gr->count[c][(long)u] += 1;
            else gr->outside[c] += 1;
        }
    gr->n += (double)(end - (vel->v + f0 * per)) / 2;
    gr->vc[0] = vc[0];
    gr->vc[1] = vc[1];
}

/* ---- combining ---------------------------------------------------------- */

/* Weighted mean of x[g*stride] over G groups with weights w, and its
 * standard error G/(G-1) sum W_g^2 (x_g - mean)^2 (W = normalised weights):
 * for equal weights the usual sd/sqrt(G) of the group means; for weights
 * equal to block sizes the pooled mean and the block-averaging error. */
static void mean_err(const double *x, size_t stride, const double *w, int G, double *mean, double *err)
{
    double W = 0, m = 0;
    for (int g = 0; g < G; g++) W += w[g];
    for (int g = 0; g < G; g++) m += w[g] * x[(size_t)g * stride];
    m /= W;
    double v = 0;
    for (int g = 0; g < G; g++) {
        double d = w[g] / W * (x[(size_t)g * stride] - m);
        v += d * d;
    }
    *mean = m;
    *err = G > 1 ? sqrt(v * G / (G - 1)) : NAN;
}

/* Per-group normalised quantities, laid out for mean_err. */
typedef struct {
    int G;
    long nb, K;
    double *w;      /* weights */
    double *T;      /* [G][3]: Tx Ty Tg */
    double *P;      /* [G][3 nb]: Px, Py, their average, bin index i = k + K */
    double *Ps;     /* [G][K + 1]: symmetrised x/y average at |c| = k w */
} per_group;

static void per_group_fill(per_group *pg, const group *gr, int G, const bins *b, int equal_weights)
{
    pg->G = G;
    pg->nb = b->nb;
    pg->K = b->K;
    pg->w = malloc((size_t)G * sizeof(double));
    pg->T = malloc((size_t)G * 3 * sizeof(double));
    pg->P = malloc((size_t)G * 3 * (size_t)b->nb * sizeof(double));
    pg->Ps = malloc((size_t)G * (size_t)(b->K + 1) * sizeof(double));
    if (!pg->w || !pg->T || !pg->P || !pg->Ps) gt_die("out of memory");
    for (int g = 0; g < G; g++) {
        double n = gr[g].n;
        pg->w[g] = equal_weights ? 1 : n;
        double *T = pg->T + 3 * g;
        T[0] = gr[g].sum2[0] / n;
        T[1] = gr[g].sum2[1] / n;
        T[2] = T[0] + T[1];
        double *P = pg->P + (size_t)g * 3 * (size_t)b->nb;
        for (long i = 0; i < b->nb; i++) {
            P[i] = gr[g].count[0][i] / (n * b->w);
            P[b->nb + i] = gr[g].count[1][i] / (n * b->w);
            P[2 * b->nb + i] = (P[i] + P[b->nb + i]) / 2;
        }
        double *Ps = pg->Ps + (size_t)g * (size_t)(b->K + 1);
        Ps[0] = P[2 * b->nb + b->K];
        for (long k = 1; k <= b->K; k++) Ps[k] = (P[2 * b->nb + b->K + k] + P[2 * b->nb + b->K - k]) / 2;
    }
}

static void per_group_free(per_group *pg)
{
    free(pg->w);
    free(pg->T);
    free(pg->P);
    free(pg->Ps);
}

/* ---- the Gaussian reference --------------------------------------------- */

/* The unit Gaussian averaged over [a, b]: (Phi(b) - Phi(a)) / (b - a), with
 * erfc in the tails so that far bins keep their digits. */
static double gauss_bin(double a, double b)
{
    double s = M_SQRT1_2, p;
    if (a >= 0) p = (erfc(a * s) - erfc(b * s)) / 2;
    else if (b <= 0) p = (erfc(-b * s) - erfc(-a * s)) / 2;
    else p = (erf(b * s) - erf(a * s)) / 2;
    return p / (b - a);
}

/* ln of gauss_bin for a >= 0, without underflow far out:
 * ln((erfc(a s) - erfc(b s)) / 2) = ln erfc(a s) + ln(1 - erfc(b s)/erfc(a s)) - ln 2. */
static double log_gauss_bin(double a, double b)
{
    double la = gsl_sf_log_erfc(a * M_SQRT1_2), lb = gsl_sf_log_erfc(b * M_SQRT1_2);
    return la + log1p(-exp(lb - la)) - M_LN2 - log(b - a);
}

/* ---- tails -------------------------------------------------------------- */

typedef struct {
    double from, to;
    const char *name;
    double slope, intercept, fit_err, jack_err;
    int points;
} fit_range;

/* y = -ln(-ln(P/P0)) where defined (0 < P < P0): 1 and *y set, else 0. */
static int tail_y(double P, double P0, double *y)
{
    if (!(P > 0) || !(P < P0)) return 0;
    *y = -log(-log(P / P0));
    return 1;
}

/* Least-squares line through (ln c_k, y_k) for the bin centres c_k in the
 * range where y is defined.  Returns the number of points; slope etc. set
 * when it is at least 3. */
static int fit_tail(const double *Ps, long K, double w, double from, double to, double *slope, double *intercept,
                    double *err)
{
    double *x = malloc((size_t)K * 2 * sizeof(double)), *y = x + K;
    if (!x) gt_die("out of memory");
    int n = 0;
    double slack = 1e-9 * w;
    for (long k = 1; k <= K; k++) {
        double c = (double)k * w;
        if (c < from - slack || c > to + slack) continue;
        double yy;
        if (!tail_y(Ps[k], Ps[0], &yy)) continue;
        x[n] = log(c);
        y[n] = yy;
        n++;
    }
    if (n >= 3) {
        double c0, c1, cov00, cov01, cov11, sumsq;
        gsl_fit_linear(x, 1, y, 1, (size_t)n, &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
        *slope = c1;
        *intercept = c0;
        *err = sqrt(cov11);
    }
    free(x);
    return n;
}

/* Bin centres in [from, to] (geometry only, whatever the data). */
static int centres_in(long K, double w, double from, double to)
{
    int n = 0;
    double slack = 1e-9 * w;
    for (long k = 1; k <= K; k++) {
        double c = (double)k * w;
        if (c >= from - slack && c <= to + slack) n++;
    }
    return n;
}

/* Fit the range on the combined Ps, then the jackknife over groups: each
 * group left out in turn, the slope of the weighted mean of the others;
 * var = (G-1)/G sum (m_(g) - mean m_(.))^2. */
static void tail_fits(const per_group *pg, const double *Ps, double w, fit_range *fr)
{
    long K = pg->K, m = K + 1;
    fr->points = fit_tail(Ps, K, w, fr->from, fr->to, &fr->slope, &fr->intercept, &fr->fit_err);
    if (fr->points < 3)
        gt_die("the %s range %g..%g has only %d bins with 0 < P(c) < P(0): too few samples for a fit (3 needed)",
               fr->name, fr->from, fr->to, fr->points);
    int G = pg->G;
    double *loo = malloc((size_t)m * sizeof(double)), *ms = malloc((size_t)G * sizeof(double));
    if (!loo || !ms) gt_die("out of memory");
    double W = 0;
    for (int g = 0; g < G; g++) W += pg->w[g];
    int failed = 0;
    for (int g = 0; g < G && !failed; g++) {
        for (long k = 0; k < m; k++) {
            double s = 0;
            for (int h = 0; h < G; h++)
                if (h != g) s += pg->w[h] * pg->Ps[(size_t)h * (size_t)m + (size_t)k];
            loo[k] = s / (W - pg->w[g]);
        }
        double b, e;
        if (fit_tail(loo, K, w, fr->from, fr->to, &ms[g], &b, &e) < 3) failed = 1;
    }
    if (failed) {
        gt_warn("the %s range %g..%g: too few points to fit with one %s left out: no jackknife error", fr->name,
                fr->from, fr->to, "block or realisation");
        fr->jack_err = NAN;
    } else {
        double mean = 0, v = 0;
        for (int g = 0; g < G; g++) mean += ms[g] / G;
        for (int g = 0; g < G; g++) v += (ms[g] - mean) * (ms[g] - mean);
        fr->jack_err = sqrt(v * (G - 1) / G);
    }
    free(loo);
    free(ms);
}

/* ---- output ------------------------------------------------------------- */

static void print_fit(FILE *fp, const fit_range *fr)
{
    fprintf(fp, "# %s-range: %.17g %.17g\n", fr->name, fr->from, fr->to);
    fprintf(fp, "# slope-%s: %.17g\n", fr->name, fr->slope);
    fprintf(fp, "# slope-%s-stderr: %.17g\n", fr->name, fr->jack_err);
    fprintf(fp, "# slope-%s-fit-stderr: %.17g\n", fr->name, fr->fit_err);
    fprintf(fp, "# intercept-%s: %.17g\n", fr->name, fr->intercept);
    fprintf(fp, "# points-%s: %d\n", fr->name, fr->points);
}

/* ---- main --------------------------------------------------------------- */

typedef struct {
    bins b;
    int blocks, ensemble, tails;
    fit_range mid, outer;
} settings;

static void parse_settings(const gt_opts *o, settings *s)
{
    memset(s, 0, sizeof *s);
    s->b.w = gt_num(o, "bin", 1e-6, 100);
    double range = gt_num(o, "range", 0, 1000);
    double kk = floor(range / s->b.w + 1e-9);
    if (kk < 1) gt_usage("--range %g is less than one --bin %g: no bin besides c = 0", range, s->b.w);
    if (kk > 1e6) gt_usage("--range %g / --bin %g makes more than 2 million bins", range, s->b.w);
    s->b.K = (long)kk;
    s->b.nb = 2 * s->b.K + 1;
    s->blocks = (int)gt_int(o, "blocks", 2, 100000);
    s->ensemble = gt_flag(o, "ensemble");
    s->tails = gt_flag(o, "tails");
    s->mid = (fit_range){gt_num(o, "mid-from", 0, INFINITY), gt_num(o, "mid-to", 0, INFINITY), "mid", 0, 0, 0, 0, 0};
    s->outer = (fit_range){gt_num(o, "outer-from", 0, INFINITY), gt_num(o, "outer-to", 0, INFINITY), "outer",
                           0, 0, 0, 0, 0};
    if (!s->tails) return;
    fit_range *fr[2] = {&s->mid, &s->outer};
    for (int i = 0; i < 2; i++) {
        if (!(fr[i]->from > 0) || !(fr[i]->from < fr[i]->to))
            gt_usage("--%s-from %g and --%s-to %g: need 0 < from < to", fr[i]->name, fr[i]->from, fr[i]->name,
                     fr[i]->to);
        double top = (double)s->b.K * s->b.w;
        if (fr[i]->to > top * (1 + 1e-9))
            gt_usage("the %s range %g..%g goes beyond the last bin centre %g (--range)", fr[i]->name, fr[i]->from,
                     fr[i]->to, top);
        int n = centres_in(s->b.K, s->b.w, fr[i]->from, fr[i]->to);
        if (n < 3)
            gt_usage("the %s range %g..%g holds %d bin centres (--bin %g, --range %g): at least 3 are needed",
                     fr[i]->name, fr[i]->from, fr[i]->to, n, s->b.w, (double)s->b.K * s->b.w);
    }
}

/* What the input gave: one group per block or realisation. */
typedef struct {
    int G;           /* groups */
    group *gr;
    int ng;          /* realisations (1 without --ensemble) */
    uint64_t frames; /* all realisations */
    uint64_t *rframes;
    uint32_t *rgrains;
    gf_scene *scene; /* of the first input */
} input;

/* Read each realisation and bin it: into the blocks of the one trajectory,
 * or into its own group with --ensemble. */
static void read_and_bin(const gt_opts *o, const settings *s, const gt_group *groups, int ng, input *in,
                         gt_ensemble *ens)
{
    memset(in, 0, sizeof *in);
    in->ng = ng;
    in->G = s->ensemble ? ng : s->blocks;
    if ((double)in->G * (double)s->b.nb > 2e7)
        gt_usage("%d %s x %ld bins is too many histograms: use a wider --bin or a smaller --range", in->G,
                 s->ensemble ? "realisations" : "blocks", s->b.nb);
    in->gr = calloc((size_t)in->G, sizeof *in->gr);
    in->rframes = calloc((size_t)ng, sizeof *in->rframes);
    in->rgrains = calloc((size_t)ng, sizeof *in->rgrains);
    if (!in->gr || !in->rframes || !in->rgrains) gt_die("out of memory");
    for (int g = 0; g < in->G; g++) group_init(&in->gr[g], &s->b);
    velocities vel = {0};
    for (int r = 0; r < ng; r++) {
        read_velocities(o, &groups[r], &vel, &in->scene, ens, r);
        double sum2[2], vc[2];
        sum_squares(&vel, 0, vel.frames, sum2);
        double n = (double)vel.frames * vel.grains;
        for (int c = 0; c < 2; c++) {
            vc[c] = sqrt(sum2[c] / n);
            if (!(vc[c] > 0)) gt_die("%s: every %s velocity is zero: no scale v_c", groups[r].paths[0], c ? "y" : "x");
        }
        if (s->ensemble) {
            histogram(&vel, 0, vel.frames, vc, &s->b, &in->gr[r]);
            in->gr[r].sum2[0] = sum2[0];
            in->gr[r].sum2[1] = sum2[1];
        } else {
            if (vel.frames < (uint64_t)s->blocks)
                gt_die("the window has %llu frames, fewer than the %d blocks of the error estimate (--blocks)",
                       (unsigned long long)vel.frames, s->blocks);
            for (int b = 0; b < s->blocks; b++) {
                uint64_t f0 = vel.frames * (uint64_t)b / (uint64_t)s->blocks;
                uint64_t f1 = vel.frames * (uint64_t)(b + 1) / (uint64_t)s->blocks;
                histogram(&vel, f0, f1, vc, &s->b, &in->gr[b]);
                sum_squares(&vel, f0, f1, in->gr[b].sum2);
            }
        }
        in->rframes[r] = vel.frames;
        in->rgrains[r] = vel.grains;
        in->frames += vel.frames;
    }
    big_free(vel.v, vel.cap * sizeof(double));
    free(vel.sum2);
}

static void input_free(input *in)
{
    for (int g = 0; g < in->G; g++) group_free(&in->gr[g]);
    free(in->gr);
    free(in->rframes);
    free(in->rgrains);
    gf_scene_free(in->scene);
}

/* The combined values and their standard errors. */
typedef struct {
    per_group pg;
    double T[3], Terr[3];
    double *P, *Perr;   /* [3 nb]: x, y, average */
    double *Ps, *Pserr; /* [K + 1]: pooled over x, y and signs */
    double samples, outside[2];
} results;

static void combine(const input *in, const settings *s, results *res)
{
    int G = in->G;
    long nb = s->b.nb, K = s->b.K;
    per_group *pg = &res->pg;
    per_group_fill(pg, in->gr, G, &s->b, s->ensemble);
    for (int q = 0; q < 3; q++) mean_err(pg->T + q, 3, pg->w, G, &res->T[q], &res->Terr[q]);
    res->P = malloc(3 * (size_t)nb * sizeof(double));
    res->Perr = malloc(3 * (size_t)nb * sizeof(double));
    res->Ps = malloc((size_t)(K + 1) * sizeof(double));
    res->Pserr = malloc((size_t)(K + 1) * sizeof(double));
    if (!res->P || !res->Perr || !res->Ps || !res->Pserr) gt_die("out of memory");
    for (long i = 0; i < 3 * nb; i++) mean_err(pg->P + i, 3 * (size_t)nb, pg->w, G, &res->P[i], &res->Perr[i]);
    for (long k = 0; k <= K; k++) mean_err(pg->Ps + k, (size_t)(K + 1), pg->w, G, &res->Ps[k], &res->Pserr[k]);
    /* the fraction beyond the last bin, weighted as P is */
    res->samples = res->outside[0] = res->outside[1] = 0;
    for (int g = 0; g < G; g++) {
        res->samples += in->gr[g].n;
        for (int c = 0; c < 2; c++)
            res->outside[c] += s->ensemble ? in->gr[g].outside[c] / in->gr[g].n / G : in->gr[g].outside[c];
    }
    if (!s->ensemble)
        for (int c = 0; c < 2; c++) res->outside[c] /= res->samples;
}

static void results_free(results *res)
{
    per_group_free(&res->pg);
    free(res->P);
    free(res->Perr);
    free(res->Ps);
    free(res->Pserr);
}

static void write_summary(FILE *fp, const settings *s, const input *in, const results *res)
{
    fprintf(fp, "# frames: %llu\n", (unsigned long long)in->frames);
    int same = 1;
    for (int r = 1; r < in->ng; r++) same &= in->rgrains[r] == in->rgrains[0];
    if (same) fprintf(fp, "# grains: %u\n", in->rgrains[0]);
    else fprintf(fp, "# grains: varies\n");
    fprintf(fp, "# samples: %.17g\n", res->samples);
    if (s->ensemble) {
        fprintf(fp, "# error: spread between %d realisations (equal weights)\n", in->ng);
        for (int r = 0; r < in->ng; r++)
            fprintf(fp, "# realisation-%d: frames %llu grains %u Tx %.17g Ty %.17g\n", r + 1,
                    (unsigned long long)in->rframes[r], in->rgrains[r], res->pg.T[3 * r], res->pg.T[3 * r + 1]);
    } else {
        uint64_t per = in->frames / (uint64_t)s->blocks;
        fprintf(fp, "# error: block averaging over %d blocks of %llu", s->blocks, (unsigned long long)per);
        if (in->frames % (uint64_t)s->blocks) fprintf(fp, "-%llu", (unsigned long long)(per + 1));
        fprintf(fp, " consecutive frames\n");
    }
    static const char *const tn[3] = {"Tx", "Ty", "Tg"};
    for (int q = 0; q < 3; q++) fprintf(fp, "# %s: %.17g\n# %s-stderr: %.17g\n", tn[q], res->T[q], tn[q], res->Terr[q]);
    fprintf(fp, "# units: T in cm^2/s^2\n");
    if (!s->ensemble) fprintf(fp, "# vcx: %.17g\n# vcy: %.17g\n", in->gr[0].vc[0], in->gr[0].vc[1]);
    fprintf(fp, "# bin: %.17g\n# range: %.17g\n", s->b.w, (double)s->b.K * s->b.w);
    fprintf(fp, "# outside-x: %.17g\n# outside-y: %.17g\n", res->outside[0], res->outside[1]);
}

static void write_histograms(FILE *fp, const settings *s, const results *res)
{
    long nb = s->b.nb, K = s->b.K;
    double w = s->b.w;
    const double *P = res->P, *E = res->Perr;
    for (long i = 0; i < nb; i++) {
        double c = (double)(i - K) * w;
        fprintf(fp, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", c, P[i], P[nb + i], P[2 * nb + i], E[i],
                E[nb + i], E[2 * nb + i], gauss_bin(c - w / 2, c + w / 2));
    }
}

static void write_tails(FILE *fp, const settings *s, const results *res)
{
    double w = s->b.w, g0 = gauss_bin(-w / 2, w / 2);
    const double *Ps = res->Ps, *E = res->Pserr;
    fprintf(fp, "# P0: %.17g\n# P0-stderr: %.17g\n", Ps[0], E[0]);
    print_fit(fp, &s->mid);
    print_fit(fp, &s->outer);
    for (long k = 1; k <= s->b.K; k++) {
        double c = (double)k * w, y;
        if (!tail_y(Ps[k], Ps[0], &y)) continue;
        double yg = -log(log(g0) - log_gauss_bin(c - w / 2, c + w / 2));
        double u = -log(Ps[k] / Ps[0]), rel = hypot(E[k] / Ps[k], E[0] / Ps[0]);
        fprintf(fp, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", c, log(c), Ps[k], E[k], y, rel / u, yg);
    }
}

int main(int argc, char **argv)
{
    signal(SIGPIPE, SIG_IGN); /* a closed output is an error code, not a signal */
    gt_opts o;
    gt_parse(&o, &tool, argc, argv);
    settings s;
    parse_settings(&o, &s);
    int ng;
    gt_group *groups = gt_groups(o.args, o.nargs, s.ensemble, &ng);
    if (s.ensemble && ng < 2) gt_usage("--ensemble needs at least 2 realisations for its errors (%d given)", ng);

    if (gt_flag(&o, "mixed") && !s.ensemble) gt_usage("--mixed goes with --ensemble");
    gt_ensemble ens;
    gt_ensemble_init(&ens, groups, ng, gt_flag(&o, "mixed"));
    gt_ensemble_open(&ens); /* a mixed ensemble is refused before any frame is read */
    input in;
    read_and_bin(&o, &s, groups, ng, &in, &ens);
    results res;
    combine(&in, &s, &res);
    if (s.tails) {
        tail_fits(&res.pg, res.Ps, s.b.w, &s.mid);
        tail_fits(&res.pg, res.Ps, s.b.w, &s.outer);
    }

    /* Nothing is written before everything is computed. */
    gt_output out;
    FILE *fp = gt_text_open(gt_str(&o, "output"), &out);
    const char *cols = s.tails
        ? "c lnc P P-stderr y y-stderr y-gauss (c = |v_i| / v_ci, bin centre; lnc = ln c; P: density of c, x and y "
          "and both signs averaged; y = -ln(-ln(P/P(0))); y-gauss: the same of the Gaussian bin averages; all "
          "dimensionless)"
        : "c Px Py P Px-stderr Py-stderr P-stderr gauss (c = v_i / v_ci, bin centre; Px, Py: probability density "
          "of c for v_x, v_y; P: their average; gauss: exp(-c^2/2)/sqrt(2 pi) averaged over the bin; all "
          "dimensionless)";
    gt_ensemble_header(fp, argc, argv, &ens, cols);
    write_summary(fp, &s, &in, &res);
    if (s.tails) write_tails(fp, &s, &res);
    else write_histograms(fp, &s, &res);
    gt_text_close(fp, &out);

    results_free(&res);
    input_free(&in);
    gt_ensemble_free(&ens);
    gt_groups_free(groups, ng);
    gt_opts_free(&o);
    return 0;
}

/* vdf.c -- what vdf computes, checked on velocities whose distribution is
 * known, written with the library:
 *  - independent Gaussian v_x, v_y (T_x = 30, T_y = 50 cm^2/s^2) for 10^6
 *    grain-frames: T within a few of its stated errors; the stated error
 *    equal to the analytic sqrt(2 T^2 / n) of independent samples within
 *    30 %; T, its block error and every histogram count equal to what this
 *    file computes from the velocities it wrote; the histogram against the
 *    Gaussian column by a chi-square test; the Gaussian column equal to the
 *    exact bin averages from GSL's CDF; tail slopes -2 within a tolerance
 *    propagated from the sample size;
 *  - Laplace (exponential) components of the same variances: the stated
 *    error against sqrt(5 T^2 / n) (fourth moment 6 T^2), slopes -1 within
 *    their sample-size tolerance;
 *  - --bin and --range respected; --ensemble with realisations of different
 *    temperatures, each scaled by its own v_c; the errors of the command
 *    line (no frames in the window, too few frames for the blocks, bad
 *    options, damaged input).
 * Tolerances: k standard errors with k = 4 or 5 (a false alarm below 1e-4
 * per check), and for estimated errors the 99.9 % range of the chi-square
 * distribution of a variance estimated from B groups. */
#include <errno.h>
#include <fcntl.h>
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

#include "gframe.h"
#include "gt_rng.h"
#include "tap.h"

static char tool[4096], dir[4096];

/* ---- synthetic streams -------------------------------------------------- */

enum { GAUSS, LAPLACE };

/* A unit-variance deviate: standard normal, or Laplace with scale 1/sqrt(2)
 * (density exp(-sqrt(2)|x|)/sqrt(2)). */
static double deviate(gt_rng *r, int dist)
{
    if (dist == GAUSS) return gt_rng_normal(r);
    double e = -log(1 - gt_rng_uniform(r)) / sqrt(2.0);
    return gt_rng_next(r) >> 63 ? e : -e;
}

/* Write n grains x frames frames of velocities sqrt(Tx) X, sqrt(Ty) Y, with
 * X, Y independent unit deviates drawn anew every hold frames (so frames are
 * correlated over hold frames), losslessly.  Keeps the (vx, vy) written in
 * *keep (2 n frames doubles) when keep is not NULL.  with_pos adds positions,
 * which vdf must skip. */
static void write_stream_hold(const char *path, uint32_t n, int frames, int hold, int dist, double Tx, double Ty,
                              uint64_t seed, int with_pos, double **keep)
{
    gt_rng r;
    gt_rng_seed(&r, seed);
    gf_scene *s = gf_scene_new();
    gf_scene_set_double(s, "L", 16);
    gf_scene_set(s, "made-by", "tests/vdf.c");
    gf_write_opts o;
    gf_write_opts_default(&o);
    for (int k = 0; k < GF_NFIELDS; k++) o.encoding[k] = GF_ENC_F64;
    o.level = 1;
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    gf_writer *w;
    if (fd < 0 || gf_writer_open(&w, fd, path, s, &o)) {
        printf("Bail out! cannot write %s\n", path);
        exit(1);
    }
    double *vel = calloc(3 * (size_t)n, sizeof(double)), *pos = calloc(3 * (size_t)n, sizeof(double));
    if (keep) *keep = malloc(2 * (size_t)n * (size_t)frames * sizeof(double));
    double sx = sqrt(Tx), sy = sqrt(Ty);
    for (int f = 0; f < frames; f++) {
        for (uint32_t i = 0; i < n; i++) {
            if (f % hold == 0) {
                vel[3 * i] = sx * deviate(&r, dist);
                vel[3 * i + 1] = sy * deviate(&r, dist);
                vel[3 * i + 2] = deviate(&r, dist);
            }
            if (keep) {
                (*keep)[2 * ((size_t)f * n + i)] = vel[3 * i];
                (*keep)[2 * ((size_t)f * n + i) + 1] = vel[3 * i + 1];
            }
            if (with_pos)
                for (int d = 0; d < 3; d++) pos[3 * i + d] = 16 * gt_rng_uniform(&r);
        }
        gf_frame fr = {.time = 0.01 * f, .step = (uint64_t)f, .n = n,
                       .fields = GF_FIELD_BIT(GF_VEL) | (with_pos ? GF_FIELD_BIT(GF_POS) : 0)};
        fr.data[GF_POS] = pos;
        fr.data[GF_VEL] = vel;
        if (gf_writer_put_frame(w, &fr)) {
            printf("Bail out! cannot write a frame to %s\n", path);
            exit(1);
        }
    }
    if (gf_writer_close(w) || close(fd)) {
        printf("Bail out! cannot close %s\n", path);
        exit(1);
    }
    free(vel);
    free(pos);
    gf_scene_free(s);
}

static void write_stream(const char *path, uint32_t n, int frames, int dist, double Tx, double Ty, uint64_t seed,
                         int with_pos, double **keep)
{
    write_stream_hold(path, n, frames, 1, dist, Tx, Ty, seed, with_pos, keep);
}

/* ---- running vdf -------------------------------------------------------- */

typedef struct {
    int status;         /* exit status, -1 when killed */
    char err[2048];     /* stderr */
    char *text;         /* stdout */
    double *rows;       /* numeric rows */
    int nrows, ncols;
} result;

/* Run vdf with the arguments args (NULL-terminated); stdin from in_path
 * when not NULL, else /dev/null. */
static result run_argv(const char *in_path, const char *const *args)
{
    const char *argv[64];
    int argc = 0;
    argv[argc++] = tool;
    for (const char *const *a = args; *a && argc < 63; a++) argv[argc++] = *a;
    argv[argc] = NULL;
    result r = {.status = -1};
    char outp[4200], errp[4200];
    snprintf(outp, sizeof outp, "%s/stdout", dir);
    snprintf(errp, sizeof errp, "%s/stderr", dir);
    pid_t pid = fork();
    if (pid == 0) {
        int i = open(in_path ? in_path : "/dev/null", O_RDONLY);
        int o = open(outp, O_WRONLY | O_CREAT | O_TRUNC, 0644), e = open(errp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (i < 0 || o < 0 || e < 0) _exit(127);
        dup2(i, 0);
        dup2(o, 1);
        dup2(e, 2);
        alarm(60);
        execv(tool, (char *const *)argv);
        _exit(127);
    }
    int ws = 0;
    if (pid > 0) waitpid(pid, &ws, 0);
    if (pid > 0 && WIFEXITED(ws)) r.status = WEXITSTATUS(ws);
    FILE *f = fopen(errp, "r");
    if (f) {
        size_t n = fread(r.err, 1, sizeof r.err - 1, f);
        r.err[n] = 0;
        fclose(f);
        /* one line for the TAP descriptions */
        while (n && r.err[n - 1] == '\n') r.err[--n] = 0;
        for (char *p = r.err; *p; p++)
            if (*p == '\n') *p = '|';
    }
    f = fopen(outp, "r");
    size_t cap = 1 << 16, len = 0;
    r.text = malloc(cap);
    if (f) {
        size_t k;
        while ((k = fread(r.text + len, 1, cap - len - 1, f)) > 0) {
            len += k;
            if (cap - len < 2) r.text = realloc(r.text, cap *= 2);
        }
        fclose(f);
    }
    r.text[len] = 0;
    /* numeric rows: every line not starting with '#' */
    int rcap = 256;
    r.rows = malloc((size_t)rcap * 16 * sizeof(double));
    for (char *line = r.text; line && *line;) {
        char *nl = strchr(line, '\n');
        if (nl) *nl = 0;
        if (*line && *line != '#') {
            double v[16];
            int k = 0;
            char *p = line, *end;
            while (k < 16) {
                v[k] = strtod(p, &end);
                if (end == p) break;
                k++;
                p = end;
            }
            if (r.nrows == 0) r.ncols = k;
            if (k == r.ncols) {
                if (r.nrows == rcap) r.rows = realloc(r.rows, (size_t)(rcap *= 2) * 16 * sizeof(double));
                memcpy(r.rows + 16 * r.nrows, v, sizeof v);
                r.nrows++;
            }
        }
        if (nl) *nl = '\n';
        line = nl ? nl + 1 : NULL;
    }
    return r;
}

static result run_in(const char *in_path, const char *arg, ...)
{
    const char *args[64];
    int n = 0;
    va_list ap;
    va_start(ap, arg);
    for (const char *a = arg; a && n < 63; a = va_arg(ap, const char *)) args[n++] = a;
    va_end(ap);
    args[n] = NULL;
    return run_argv(in_path, args);
}

#define run(...) run_in(NULL, __VA_ARGS__)

static void release(result *r)
{
    free(r->text);
    free(r->rows);
}

static double cell(const result *r, int row, int col) { return r->rows[16 * row + col]; }

/* The value of a "# key: value" line, NAN when absent. */
static double key(const result *r, const char *k)
{
    char pat[128];
    snprintf(pat, sizeof pat, "\n# %s: ", k);
    const char *p = strstr(r->text, pat);
    return p ? strtod(p + strlen(pat), NULL) : NAN;
}

/* ---- what this file computes itself ------------------------------------- */

/* Exact mean of v^2 (component c) over frames [f0, f1). */
static double mean_sq(const double *v, uint32_t n, int f0, int f1, int c)
{
    double s = 0;
    for (size_t i = (size_t)f0 * n; i < (size_t)f1 * n; i++) s += v[2 * i + c] * v[2 * i + c];
    return s / ((double)(f1 - f0) * n);
}

/* The block-averaging error of the pooled mean of v^2 as the man page
 * defines it: B consecutive blocks (frame f in block floor(f B / F)),
 * var = B/(B-1) sum_b (n_b/n)^2 (T_b - T)^2.  q = 0, 1: x, y; 2: x + y. */
static double block_err(const double *v, uint32_t n, int F, int B, int q)
{
    double T = q == 2 ? mean_sq(v, n, 0, F, 0) + mean_sq(v, n, 0, F, 1) : mean_sq(v, n, 0, F, q), s = 0;
    for (int b = 0; b < B; b++) {
        int f0 = (int)((long)F * b / B), f1 = (int)((long)F * (b + 1) / B);
        double Tb = q == 2 ? mean_sq(v, n, f0, f1, 0) + mean_sq(v, n, f0, f1, 1) : mean_sq(v, n, f0, f1, q);
        double wb = (double)(f1 - f0) / F;
        s += wb * wb * (Tb - T) * (Tb - T);
    }
    return sqrt(s * B / (B - 1));
}

/* Probability of the unit Gaussian in [a, b], from GSL's CDF. */
static double gauss_prob(double a, double b)
{
    return a >= 0 ? gsl_cdf_ugaussian_Q(a) - gsl_cdf_ugaussian_Q(b) : gsl_cdf_ugaussian_P(b) - gsl_cdf_ugaussian_P(a);
}

/* Probability of the unit-variance Laplace in [a, b]. */
static double laplace_prob(double a, double b)
{
    double r = sqrt(2.0);
    if (a >= 0) return (exp(-r * a) - exp(-r * b)) / 2;
    if (b <= 0) return laplace_prob(-b, -a);
    return 1 - (exp(-r * b) + exp(r * a)) / 2;
}

/* The slope vdf should find on the exact bin probabilities of the
 * distribution, and its standard error from Poisson counts of n samples per
 * component: the unweighted least-squares slope m = sum a_k y_k (a_k =
 * (x_k - mean x) / Sxx) of y_k = -ln(-ln(p_k / p_0)) against x_k = ln c_k,
 * with p_k pooled over x, y and both signs (4 n w p_k counts) and p_0 over
 * the central bins of x and y (2 n w p_0); dy_k = (dp_0/p_0 - dp_k/p_k) / u_k
 * with u_k = ln(p_0 / p_k), so var m = sum a_k^2 / (u_k^2 4 n w p_k) +
 * (sum a_k / u_k)^2 / (2 n w p_0). */
static void expected_slope(int dist, double w, double from, double to, double n, double *m, double *sd)
{
    double (*prob)(double, double) = dist == GAUSS ? gauss_prob : laplace_prob;
    double x[1000], y[1000], u[1000], p[1000];
    int k0 = 0;
    double p0 = prob(-w / 2, w / 2) / w;
    for (int k = 1; k < 1000; k++) {
        double c = k * w;
        if (c < from - 1e-9 || c > to + 1e-9) continue;
        p[k0] = prob(c - w / 2, c + w / 2) / w;
        u[k0] = log(p0 / p[k0]);
        x[k0] = log(c);
        y[k0] = -log(u[k0]);
        k0++;
    }
    double mx = 0, my = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < k0; i++) mx += x[i] / k0, my += y[i] / k0;
    for (int i = 0; i < k0; i++) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
    *m = sxy / sxx;
    double v = 0, s0 = 0;
    for (int i = 0; i < k0; i++) {
        double a = (x[i] - mx) / sxx;
        v += a * a / (u[i] * u[i] * 4 * n * w * p[i]);
        s0 += a / u[i];
    }
    v += s0 * s0 / (2 * n * w * p0);
    *sd = sqrt(v);
}

/* Chi-square of the histogram column col (1: x, 2: y) of r against the
 * expected counts n w gauss (column 7) over the bins expecting at least 5
 * (where the Pearson statistic is close to chi-square); *dof gets the number
 * of bins used.  Counting dof = bins is conservative: the counts are
 * multinomial (one constraint) and v_c is fitted to the same samples. */
static double chi_square(const result *r, int col, double n, double w, int *dof)
{
    double chi = 0;
    *dof = 0;
    for (int i = 0; i < r->nrows; i++) {
        double E = n * w * cell(r, i, 7), O = n * w * cell(r, i, col);
        if (E < 5) continue;
        chi += (O - E) * (O - E) / E;
        (*dof)++;
    }
    return chi;
}

/* The chi-square of a variance estimated from G groups, as a ratio of
 * standard deviations: the central 99.9 % range of sqrt(chi2_{G-1}/(G-1)). */
static void sd_ratio_range(int G, double *lo, double *hi)
{
    *lo = sqrt(gsl_cdf_chisq_Pinv(0.0005, G - 1) / (G - 1));
    *hi = sqrt(gsl_cdf_chisq_Pinv(0.9995, G - 1) / (G - 1));
}

/* ---- the checks --------------------------------------------------------- */

#define N 1000
#define F 1000
static const double TX = 30, TY = 50;

static void test_gaussian(void)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/gauss.gfr", dir);
    double *v;
    write_stream(path, N, F, GAUSS, TX, TY, 1, 0, &v);
    const double n = (double)N * F;

    result r = run(path, NULL);
    ok(r.status == 0, "Gaussian: vdf runs (%s)", r.err);
    ok(key(&r, "samples") == n && key(&r, "frames") == F && key(&r, "grains") == N,
       "Gaussian: reports %g samples of %d frames of %d grains", n, F, N);
    double T[3] = {key(&r, "Tx"), key(&r, "Ty"), key(&r, "Tg")};
    double E[3] = {key(&r, "Tx-stderr"), key(&r, "Ty-stderr"), key(&r, "Tg-stderr")};
    double truth[3] = {TX, TY, TX + TY};
    double own[3] = {mean_sq(v, N, 0, F, 0), mean_sq(v, N, 0, F, 1), 0};
    own[2] = own[0] + own[1];
    static const char *const name[3] = {"Tx", "Ty", "Tg"};
    for (int q = 0; q < 3; q++) {
        ok(fabs(T[q] - own[q]) <= 1e-12 * own[q], "Gaussian: %s = %.10g is the mean of the squares written (%.10g)",
           name[q], T[q], own[q]);
        ok(fabs(T[q] - truth[q]) < 4 * E[q], "Gaussian: %s = %.5g within 4 stated errors (%.3g) of %g", name[q], T[q],
           E[q], truth[q]);
        double be = block_err(v, N, F, 20, q);
        ok(fabs(E[q] - be) <= 1e-9 * be, "Gaussian: %s-stderr %.10g is the 20-block error as defined (%.10g)", name[q],
           E[q], be);
    }
    double w = 0.1;
    ok(r.nrows == 121 && r.ncols == 8, "Gaussian: 121 rows (c = -6 .. 6 by 0.1) of 8 columns (%d x %d)", r.nrows,
       r.ncols);
    /* centres, the Gaussian column, normalisation, the average column */
    int centres = 1, gcol = 1, avg = 1;
    double norm[2] = {key(&r, "outside-x"), key(&r, "outside-y")};
    for (int i = 0; i < r.nrows; i++) {
        double c = (i - 60) * w;
        centres &= fabs(cell(&r, i, 0) - c) < 1e-12;
        double g = gauss_prob(c - w / 2, c + w / 2) / w;
        gcol &= fabs(cell(&r, i, 7) - g) <= 1e-12 * g + 1e-300;
        avg &= fabs(cell(&r, i, 3) - (cell(&r, i, 1) + cell(&r, i, 2)) / 2) <= 1e-15;
        norm[0] += cell(&r, i, 1) * w;
        norm[1] += cell(&r, i, 2) * w;
    }
    ok(centres, "Gaussian: bin centres are k * 0.1");
    ok(gcol, "Gaussian: the gauss column is the exact bin average of the unit Gaussian (GSL CDF)");
    ok(avg, "Gaussian: P is the average of Px and Py");
    ok(fabs(norm[0] - 1) < 1e-12 && fabs(norm[1] - 1) < 1e-12,
       "Gaussian: sum P dc + outside fraction = 1 (x: 1 %+.2g, y: 1 %+.2g)", norm[0] - 1, norm[1] - 1);
    /* every count equal to this file's binning with v_c = sqrt(T) */
    double *cnt = calloc(2 * 121, sizeof(double));
    for (int c = 0; c < 2; c++) {
        double vc = sqrt(own[c]);
        for (size_t i = 0; i < (size_t)n; i++) {
            double k = floor(v[2 * i + c] / vc / w + 0.5);
            if (fabs(k) <= 60) cnt[121 * c + (int)k + 60] += 1;
        }
    }
    double worst = 0;
    for (int c = 0; c < 2; c++)
        for (int i = 0; i < 121; i++) worst = fmax(worst, fabs(cell(&r, i, 1 + c) * n * w - cnt[121 * c + i]));
    ok(worst <= 2.5, "Gaussian: every bin holds the count this test finds binning the same samples (worst %.3g)",
       worst);
    free(cnt);
    for (int c = 0; c < 2; c++) {
        int dof;
        double chi = chi_square(&r, 1 + c, n, w, &dof), lim = gsl_cdf_chisq_Qinv(1e-3, dof);
        ok(chi < lim, "Gaussian: %c histogram against the gauss column: chi2 = %.1f for %d bins < %.1f (p = 0.001)",
           "xy"[c], chi, dof, lim);
    }
    /* the stated errors of P against Poisson sqrt(p / (n w)): averaged over
     * the 61 central bins, the ratio is 1 within a few % */
    double ratio = 0;
    int nr = 0;
    for (int i = 30; i <= 90; i++)
        for (int c = 0; c < 2; c++) {
            ratio += cell(&r, i, 4 + c) / sqrt(cell(&r, i, 7) / (n * w));
            nr++;
        }
    ratio /= nr;
    ok(fabs(ratio - 1) < 0.1, "Gaussian: the errors of P are Poisson for independent samples (mean ratio %.3f)", ratio);
    release(&r);

    /* the block error against the analytic error: 100 blocks estimate it to
     * +-10 % (sd), the 99.9 % range is within 30 % */
    r = run(path, "--blocks", "100", NULL);
    double lo, hi;
    sd_ratio_range(100, &lo, &hi);
    double an[3] = {sqrt(2 * TX * TX / n), sqrt(2 * TY * TY / n), sqrt((2 * TX * TX + 2 * TY * TY) / n)};
    for (int q = 0; q < 3; q++) {
        double e = key(&r, q == 0 ? "Tx-stderr" : q == 1 ? "Ty-stderr" : "Tg-stderr");
        ok(e / an[q] > lo && e / an[q] < hi && fabs(e / an[q] - 1) < 0.3,
           "Gaussian, 100 blocks: %s-stderr %.4g against sqrt(2 T^2/n) = %.4g (ratio %.3f in [%.2f, %.2f])", name[q],
           e, an[q], e / an[q], lo, hi);
    }
    release(&r);

    /* tails */
    r = run("--tails", path, NULL);
    ok(r.status == 0 && r.ncols == 7, "Gaussian --tails: runs, 7 columns (%s)", r.err);
    struct {
        const char *name;
        double from, to;
    } rg[2] = {{"mid", 0.5, 1.5}, {"outer", 1.5, 3.5}};
    for (int j = 0; j < 2; j++) {
        char k1[64], k2[64];
        snprintf(k1, sizeof k1, "slope-%s", rg[j].name);
        snprintf(k2, sizeof k2, "slope-%s-stderr", rg[j].name);
        double m = key(&r, k1), e = key(&r, k2), me, sd;
        expected_slope(GAUSS, w, rg[j].from, rg[j].to, n, &me, &sd);
        ok(fabs(me + 2) < 0.01, "Gaussian: the exact bins give slope %.4f ~ -2 over %g..%g (binning bias < 0.01)", me,
           rg[j].from, rg[j].to);
        ok(fabs(m - me) < 5 * sd, "Gaussian: slope-%s %.4f = %.4f within 5 sd (sd %.3g from the sample size)",
           rg[j].name, m, me, sd);
        sd_ratio_range(20, &lo, &hi);
        ok(e / sd > lo && e / sd < hi, "Gaussian: slope-%s-stderr %.3g (jackknife, 20 blocks) against %.3g (ratio %.2f)",
           rg[j].name, e, sd, e / sd);
    }
    /* the tail rows: y-gauss is the transform of the exact bin averages */
    int yg = 1;
    double p0 = gauss_prob(-w / 2, w / 2) / w;
    for (int i = 0; i < r.nrows; i++) {
        double c = cell(&r, i, 0), g = gauss_prob(c - w / 2, c + w / 2) / w;
        double want = -log(-log(g / p0));
        yg &= fabs(cell(&r, i, 6) - want) < 1e-9 * fmax(1, fabs(want));
        yg &= fabs(cell(&r, i, 1) - log(c)) < 1e-14;
        double y = -log(-log(cell(&r, i, 2) / key(&r, "P0")));
        yg &= fabs(cell(&r, i, 4) - y) < 1e-12 * fmax(1, fabs(y));
    }
    ok(yg && r.nrows > 40, "Gaussian --tails: %d rows with ln c, y = -ln(-ln(P/P0)) and the Gaussian's y", r.nrows);
    release(&r);
    free(v);
}

static void test_laplace(void)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/laplace.gfr", dir);
    write_stream(path, N, F, LAPLACE, TX, TY, 2, 0, NULL);
    const double n = (double)N * F;
    result r = run("--blocks", "100", path, NULL);
    double lo, hi;
    sd_ratio_range(100, &lo, &hi);
    double an[2] = {sqrt(5 * TX * TX / n), sqrt(5 * TY * TY / n)};
    double truth[2] = {TX, TY};
    for (int q = 0; q < 2; q++) {
        double T = key(&r, q ? "Ty" : "Tx"), e = key(&r, q ? "Ty-stderr" : "Tx-stderr");
        ok(fabs(T - truth[q]) < 4 * e, "Laplace: T%c = %.5g within 4 stated errors (%.3g) of %g", "xy"[q], T, e,
           truth[q]);
        ok(e / an[q] > lo && e / an[q] < hi, "Laplace: T%c-stderr %.4g against sqrt(5 T^2/n) = %.4g (ratio %.3f)",
           "xy"[q], e, an[q], e / an[q]);
    }
    int dof;
    double chi = chi_square(&r, 1, n, 0.1, &dof);
    ok(chi > 100 * dof, "Laplace: the histogram is far from the Gaussian column (chi2 = %.3g for %d bins)", chi, dof);
    release(&r);
    r = run("--tails", path, NULL);
    struct {
        const char *name;
        double from, to;
    } rg[2] = {{"mid", 0.5, 1.5}, {"outer", 1.5, 3.5}};
    for (int j = 0; j < 2; j++) {
        char k1[64];
        snprintf(k1, sizeof k1, "slope-%s", rg[j].name);
        double m = key(&r, k1), me, sd;
        expected_slope(LAPLACE, 0.1, rg[j].from, rg[j].to, n, &me, &sd);
        ok(fabs(me + 1) < 0.05,
           "Laplace: the exact bins give slope %.4f ~ -1 over %g..%g (P(0) from the central bin: bias %.3f)", me,
           rg[j].from, rg[j].to, me + 1);
        ok(fabs(m - me) < 5 * sd, "Laplace: slope-%s %.4f = %.4f within 5 sd (sd %.3g from the sample size)",
           rg[j].name, m, me, sd);
        ok(fabs(m + 1) < 0.1, "Laplace: slope-%s %.4f is near -1", rg[j].name, m);
    }
    release(&r);
}

static void test_bins(void)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/gauss.gfr", dir);
    const double n = (double)N * F;
    result r = run("--bin", "0.25", "--range", "4", path, NULL);
    int good = r.status == 0 && r.nrows == 33 && key(&r, "bin") == 0.25 && key(&r, "range") == 4;
    for (int i = 0; good && i < r.nrows; i++) good &= fabs(cell(&r, i, 0) - 0.25 * (i - 16)) < 1e-12;
    ok(good, "--bin 0.25 --range 4: 33 bins centred on -4, -3.75, .. 4 (%d rows; %s)", r.nrows, r.err);
    double s = key(&r, "outside-x");
    for (int i = 0; i < r.nrows; i++) s += cell(&r, i, 1) * 0.25;
    double out = key(&r, "outside-x"), pout = 2 * gsl_cdf_ugaussian_Q(4.125);
    ok(fabs(s - 1) < 1e-12 && fabs(out - pout) < 5 * sqrt(pout / n) + 1 / n,
       "--bin 0.25 --range 4: normalised over all samples; %.3g outside |c| > 4.125 (Gaussian %.3g)", out, pout);
    int dof;
    double chi = chi_square(&r, 2, n, 0.25, &dof), lim = gsl_cdf_chisq_Qinv(1e-3, dof);
    ok(chi < lim, "--bin 0.25: y histogram against the gauss column: chi2 = %.1f for %d bins < %.1f", chi, dof, lim);
    double g0 = gauss_prob(-0.125, 0.125) / 0.25;
    ok(fabs(cell(&r, 16, 7) - g0) < 1e-12, "--bin 0.25: central gauss %.10g is the bin average %.10g, not 1/sqrt(2 pi)",
       cell(&r, 16, 7), g0);
    release(&r);
    r = run("--bin", "0.3", "--range", "1", path, NULL);
    ok(r.status == 0 && r.nrows == 7 && fabs(cell(&r, 6, 0) - 0.9) < 1e-12 && fabs(key(&r, "range") - 0.9) < 1e-12,
       "--bin 0.3 --range 1: the last centre is 0.9, the largest multiple of the bin within the range (%d rows)",
       r.nrows);
    release(&r);
    r = run("--tails", "--bin", "0.2", "--mid-from", "0.4", "--mid-to", "1.6", "--outer-from", "2", "--outer-to", "3",
            path, NULL);
    ok(r.status == 0 && key(&r, "points-mid") == 7 && key(&r, "points-outer") == 6,
       "--tails --bin 0.2 with other ranges: 7 and 6 points fitted (%g, %g; %s)", key(&r, "points-mid"),
       key(&r, "points-outer"), r.err);
    release(&r);
}

static void test_ensemble(void)
{
    /* 10 realisations of 100 grains x 100 frames, at alternating
     * temperatures: each is scaled by its own v_c, so the mean histogram is
     * still the unit Gaussian, and T is the mean of the realisations'. */
    enum { R = 10, NE = 100, FE = 100 };
    char paths[R][4200];
    const char *args[R + 3];
    double Tr[R][2], *v;
    int a = 0;
    args[a++] = "--ensemble";
    for (int i = 0; i < R; i++) {
        snprintf(paths[i], sizeof paths[i], "%s/real%d.gfr", dir, i);
        double s = i % 2 ? 2 : 1;
        write_stream(paths[i], NE, FE, GAUSS, s * TX, s * TY, 100 + i, 1, &v);
        Tr[i][0] = mean_sq(v, NE, 0, FE, 0);
        Tr[i][1] = mean_sq(v, NE, 0, FE, 1);
        free(v);
        args[a++] = paths[i];
    }
    args[a] = NULL;
    result r = run_argv(NULL, args);
    ok(r.status == 0 && key(&r, "samples") == (double)R * NE * FE, "--ensemble of %d realisations runs (%s)", R, r.err);
    double m = 0, s2 = 0;
    for (int i = 0; i < R; i++) m += Tr[i][0] / R;
    for (int i = 0; i < R; i++) s2 += (Tr[i][0] - m) * (Tr[i][0] - m);
    double e = sqrt(s2 / (R - 1) / R);
    ok(fabs(key(&r, "Tx") - m) < 1e-12 * m && fabs(key(&r, "Tx-stderr") - e) < 1e-9 * e,
       "--ensemble: Tx %.8g +- %.4g is the mean of the realisations and its sd/sqrt(R) (%.8g +- %.4g)", key(&r, "Tx"),
       key(&r, "Tx-stderr"), m, e);
    int dof;
    double n = (double)NE * FE, chi = 0;
    /* the mean of R histograms of n samples each: Poisson variance p/(R n w) */
    dof = 0;
    for (int i = 0; i < r.nrows; i++) {
        double E = cell(&r, i, 7), O = cell(&r, i, 1);
        if (n * R * 0.1 * E < 5) continue;
        chi += (O - E) * (O - E) / (E / (R * n * 0.1));
        dof++;
    }
    double lim = gsl_cdf_chisq_Qinv(1e-3, dof);
    ok(chi < lim, "--ensemble: each realisation scaled by its own v_c: Gaussian again (chi2 = %.1f, %d bins < %.1f)",
       chi, dof, lim);
    release(&r);
    /* several files without --ensemble are one trajectory: a realisation
     * cut in two by gframe gives the table of the whole */
    char gframe[4200], pa[4300], pb[4300], cmd[30000];
    snprintf(gframe, sizeof gframe, "%s", tool);
    strcpy(strrchr(gframe, '/') + 1, "gframe");
    snprintf(pa, sizeof pa, "%s/part-a.gfr", dir);
    snprintf(pb, sizeof pb, "%s/part-b.gfr", dir);
    snprintf(cmd, sizeof cmd, "'%s' cat --to 0.495 -o '%s' '%s' && '%s' cat --from 0.495 -o '%s' '%s'", gframe, pa,
             args[1], gframe, pb, args[1]);
    if (access(gframe, X_OK) || system(cmd)) {
        printf("ok %d # skip no gframe to cut a stream\n", ++tap_n);
    } else {
        result whole = run("--blocks", "10", args[1], NULL);
        r = run("--blocks", "10", pa, pb, NULL);
        int same = r.status == 0 && r.nrows == whole.nrows && key(&r, "frames") == FE &&
                   key(&r, "Tx") == key(&whole, "Tx") && key(&r, "Tg-stderr") == key(&whole, "Tg-stderr");
        for (int i = 0; same && i < r.nrows; i++)
            for (int c = 0; c < r.ncols; c++) same &= cell(&r, i, c) == cell(&whole, i, c);
        ok(same, "two files without --ensemble are one trajectory: the halves give the table of the whole (%s)", r.err);
        release(&whole);
        release(&r);
    }
    r = run("--ensemble", args[1], NULL);
    ok(r.status == 2 && strstr(r.err, "realisation"), "--ensemble with one realisation: usage error (%d: %s)", r.status,
       r.err);
    release(&r);
}

/* Frames correlated over 10 frames: n / 10 independent samples.  The block
 * error must see it (blocks of 50 frames), the naive sqrt(2 T^2 / n) not. */
static void test_correlated(void)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/held.gfr", dir);
    enum { NC = 200, FC = 1000, HOLD = 10 };
    write_stream_hold(path, NC, FC, HOLD, GAUSS, TX, TY, 7, 0, NULL);
    result r = run(path, NULL);
    double n = (double)NC * FC, e = key(&r, "Tx-stderr"), naive = sqrt(2 * TX * TX / n), an = naive * sqrt(HOLD);
    double lo, hi;
    sd_ratio_range(20, &lo, &hi);
    ok(r.status == 0 && e / an > lo && e / an < hi,
       "correlated frames: Tx-stderr %.4g against sqrt(2 T^2 / (n / %d)) = %.4g (ratio %.2f in [%.2f, %.2f]), "
       "not the naive %.4g",
       e, HOLD, an, e / an, lo, hi, naive);
    ok(fabs(key(&r, "Tx") - TX) < 4 * e, "correlated frames: Tx %.4g within 4 errors of %g", key(&r, "Tx"), TX);
    release(&r);
}

/* --every, a pipe (not seekable) with --from, and --ensemble --tails. */
static void test_streams(void)
{
    char path[4200], gframe[4200], cmd[20000], out[4300];
    snprintf(path, sizeof path, "%s/real0.gfr", dir);
    result r = run("--every", "2", "--blocks", "10", path, NULL);
    ok(r.status == 0 && key(&r, "frames") == 50, "--every 2 keeps 50 of 100 frames (%g)", key(&r, "frames"));
    release(&r);
    snprintf(gframe, sizeof gframe, "%s", tool);
    strcpy(strrchr(gframe, '/') + 1, "gframe");
    snprintf(out, sizeof out, "%s/piped.txt", dir);
    snprintf(cmd, sizeof cmd, "'%s' cat '%s' | '%s' --from 0.5 --blocks 10 -o '%s'", gframe, path, tool, out);
    if (access(gframe, X_OK)) {
        printf("ok %d # skip no gframe for a pipe\n", ++tap_n);
    } else {
        int st = system(cmd);
        result a = run("--from", "0.5", "--blocks", "10", path, NULL);
        FILE *f = fopen(out, "r");
        char line[4096];
        int same = st == 0 && f != NULL, row = 0;
        while (same && fgets(line, sizeof line, f)) {
            if (line[0] == '#') continue;
            char *p = line, *end;
            for (int c = 0; c < a.ncols; c++) {
                same &= strtod(p, &end) == cell(&a, row, c);
                p = end;
            }
            row++;
        }
        if (f) fclose(f);
        ok(same && row == a.nrows && key(&a, "frames") == 50,
           "a pipe with --from gives the table of the file (%d rows)", row);
        release(&a);
    }
    const char *args[] = {"--ensemble", "--tails", "--outer-to", "3", NULL, NULL, NULL, NULL, NULL, NULL};
    char p[5][4200];
    for (int i = 0; i < 5; i++) {
        snprintf(p[i], sizeof p[i], "%s/real%d.gfr", dir, i);
        args[4 + i] = p[i];
    }
    r = run_argv(NULL, args);
    double m = key(&r, "slope-mid"), e = key(&r, "slope-mid-stderr");
    ok(r.status == 0 && fabs(m + 2) < 5 * e && e > 0 && e < 0.5,
       "--ensemble --tails: slope-mid %.3f +- %.3f (jackknife over 5 realisations) (%s)", m, e, r.err);
    release(&r);
}

static void test_errors(void)
{
    char path[4200], bad[4200], cmd[9000];
    snprintf(path, sizeof path, "%s/real0.gfr", dir);
    result r = run("--from", "1000", path, NULL);
    ok(r.status == 1 && strstr(r.err, "no frames"), "a window with no frames is refused, exit 1 (%s)", r.err);
    release(&r);
    r = run("--to", "-1", path, NULL);
    ok(r.status == 1 && strstr(r.err, "no frames"), "--to before the first frame: refused, exit 1");
    release(&r);
    r = run("--from", "0.5", "--to", "0.6", path, NULL);
    ok(r.status == 1 && strstr(r.err, "blocks"), "11 frames, 20 blocks: refused, exit 1 (%s)", r.err);
    release(&r);
    r = run("--from", "0.5", "--to", "0.6", "--blocks", "11", path, NULL);
    ok(r.status == 0 && key(&r, "frames") == 11, "11 frames in 11 blocks: accepted");
    release(&r);
    /* usage errors: the options, then the file */
    const char *usage[][7] = {{"--bin", "0"},
                              {"--bin", "x"},
                              {"--range", "0.05"},
                              {"--blocks", "1"},
                              {"--tails", "--mid-to", "0.6"},
                              {"--tails", "--outer-from", "4", "--outer-to", "3"},
                              {"--nonsense"}};
    for (size_t i = 0; i < sizeof usage / sizeof *usage; i++) {
        const char *args[8];
        char what[256] = "";
        int k = 0;
        for (; usage[i][k]; k++) {
            args[k] = usage[i][k];
            snprintf(what + strlen(what), sizeof what - strlen(what), " %s", usage[i][k]);
        }
        args[k++] = path;
        args[k] = NULL;
        r = run_argv(NULL, args);
        ok(r.status == 2, "usage error exits 2:%s (%s)", what, r.err);
        release(&r);
    }
    r = run("--tails", "--range", "3", path, NULL);
    ok(r.status == 2 && strstr(r.err, "outer"), "--tails with the outer range beyond --range: usage error (%s)", r.err);
    release(&r);
    /* damaged: cut the file short */
    snprintf(bad, sizeof bad, "%s/cut.gfr", dir);
    struct stat st;
    stat(path, &st);
    snprintf(cmd, sizeof cmd, "head -c %lld '%s' > '%s'", (long long)st.st_size / 2, path, bad);
    if (system(cmd)) diag("could not cut %s", path);
    r = run(bad, NULL);
    ok(r.status == 1 && strstr(r.err, "cut.gfr") && strstr(r.err, "record"),
       "a truncated stream is refused with the library's place (%s)", r.err);
    release(&r);
    r = run("/nonexistent/x.gfr", NULL);
    ok(r.status == 1 && strstr(r.err, "x.gfr"), "a missing file: exit 1 (%s)", r.err);
    release(&r);
    /* stdin gives the same table */
    result a = run("--blocks", "10", path, NULL), b = run_in(path, "--blocks", "10", NULL);
    int same = a.nrows == b.nrows && a.nrows > 0 && key(&a, "Tg") == key(&b, "Tg");
    for (int i = 0; same && i < a.nrows; i++)
        for (int c = 0; c < a.ncols; c++) same &= cell(&a, i, c) == cell(&b, i, c);
    ok(same, "standard input gives the same table as the file");
    release(&a);
    release(&b);
    /* -o FILE */
    char outp[4300];
    snprintf(outp, sizeof outp, "%s/table.txt", dir);
    r = run("-o", outp, "--blocks", "10", path, NULL);
    FILE *f = fopen(outp, "r");
    char line[256] = "";
    if (f) {
        if (!fgets(line, sizeof line, f)) line[0] = 0;
        fclose(f);
    }
    ok(r.status == 0 && r.text[0] == 0 && !strncmp(line, "# vdf", 5), "-o FILE writes the table there, nothing to stdout");
    release(&r);
}

int main(void)
{
    int st = tap_tool_and_dir("vdf", tool, sizeof tool, dir, sizeof dir);
    if (st) return st < 0;
    test_gaussian();
    test_laplace();
    test_bins();
    test_ensemble();
    test_correlated();
    test_streams();
    test_errors();
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd)) diag("could not remove %s", dir);
    return done();
}

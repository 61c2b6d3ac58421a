/* rdf.c -- what rdf promises, checked on streams written here with the
 * library and numbers known without the tool:
 *  - three grains by hand: exact pair counts per bin, across the periodic
 *    boundary (minimum image), g from the formula, zero error for frames
 *    with the same distances, in units of sigma for sigma = 1 and 0.44 cm;
 *  - a 10 x 10 square lattice (spacing sigma, L = 10 sigma): the counts of
 *    every bin equal the lattice sums (4 neighbours at 1, 4 at sqrt 2, 4 at
 *    2, 8 at sqrt 5, ...) and are zero between, by the cell list too;
 *  - uniform random points (an ideal gas): the counts agree with their
 *    expectation N (N - 1) / L^2 * shell area per frame by a Pearson
 *    chi-square test, and the block standard errors with the exact variance
 *    of the counts; --ensemble averages realisations as documented;
 *  - the cell list counts exactly what the all-pairs search counts, for
 *    clustered configurations with grains on cell boundaries;
 *  - rmax beyond L/2 is refused (and L/2 itself accepted).
 * Command-line behaviour (messages, exit codes, pipes) is in rdf_cli.sh. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gsl/gsl_cdf.h>

#include "gframe.h"
#include "gt_rng.h"
#include "tap.h"

#define PI 3.14159265358979323846

static char tool[4096], dir[4096];

static char *path_in_dir(const char *name)
{
    static char buf[16][4200];
    static int k;
    char *b = buf[k++ % 16];
    snprintf(b, sizeof buf[0], "%s/%s", dir, name);
    return b;
}

/* ---- writing streams ------------------------------------------------- */

/* Write nf frames of n grains, positions pos[f][3 n], times 0.1 f, f64
 * (lossless).  L and sigma go into the scene when positive. */
static void write_stream(const char *path, double L, double sigma, uint32_t n, int nf, double *const *pos)
{
    gf_scene *s = gf_scene_new();
    if (L > 0) gf_scene_set_double(s, "L", L);
    if (sigma > 0) gf_scene_set_double(s, "sigma", sigma);
    gf_write_opts o;
    gf_write_opts_default(&o);
    for (int k = 0; k < GF_NFIELDS; k++) o.encoding[k] = GF_ENC_F64;
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    gf_writer *w = NULL;
    int rc = fd < 0 ? GF_ESYS : gf_writer_open(&w, fd, path, s, &o);
    for (int f = 0; !rc && f < nf; f++) {
        gf_frame fr = {.time = 0.1 * f, .step = (uint64_t)f, .n = n, .fields = GF_FIELD_BIT(GF_POS)};
        fr.data[GF_POS] = pos[f];
        rc = gf_writer_put_frame(w, &fr);
    }
    if (w) {
        int rc2 = gf_writer_close(w);
        if (!rc) rc = rc2;
    }
    if (fd >= 0) close(fd);
    gf_scene_free(s);
    if (rc) {
        printf("Bail out! cannot write %s: %s\n", path, gf_strerror(rc));
        exit(1);
    }
}

static double **alloc_frames(int nf, uint32_t n)
{
    double **p = calloc((size_t)nf, sizeof *p);
    for (int f = 0; f < nf; f++) p[f] = calloc(3 * (size_t)n, sizeof **p);
    return p;
}

static void free_frames(double **p, int nf)
{
    for (int f = 0; f < nf; f++) free(p[f]);
    free(p);
}

/* ---- running rdf and reading its table ------------------------------- */

#define MAXKEYS 64
typedef struct {
    int status;
    char err[2048];
    int nrows;
    double *r, *g, *se;
    uint64_t *pairs;
    char key[MAXKEYS][32], value[MAXKEYS][256];
    int nkeys;
    char *text; /* the whole output */
} table;

static const char *summary(const table *t, const char *key)
{
    for (int i = 0; i < t->nkeys; i++)
        if (!strcmp(t->key[i], key)) return t->value[i];
    return "";
}

static double summary_num(const table *t, const char *key) { return strtod(summary(t, key), NULL); }

static void table_free(table *t)
{
    free(t->r), free(t->g), free(t->se), free(t->pairs), free(t->text);
    memset(t, 0, sizeof *t);
}

/* Run rdf with the NULL-terminated arguments and parse what it wrote. */
static table run(const char *arg, ...)
{
    const char *argv[64];
    int argc = 0;
    argv[argc++] = tool;
    va_list ap;
    va_start(ap, arg);
    for (const char *a = arg; a && argc < 63; a = va_arg(ap, const char *)) argv[argc++] = a;
    va_end(ap);
    argv[argc] = NULL;
    table t;
    memset(&t, 0, sizeof t);
    t.status = -1;
    static char outp[4200], errp[4200];
    snprintf(outp, sizeof outp, "%s/stdout", dir);
    snprintf(errp, sizeof errp, "%s/stderr", dir);
    pid_t pid = fork();
    if (pid == 0) {
        int o = open(outp, O_WRONLY | O_CREAT | O_TRUNC, 0644), e = open(errp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (o < 0 || e < 0) _exit(127);
        dup2(o, 1);
        dup2(e, 2);
        alarm(60);
        execv(tool, (char *const *)argv);
        _exit(127);
    }
    int ws = 0;
    if (pid > 0) waitpid(pid, &ws, 0);
    if (pid > 0 && WIFEXITED(ws)) t.status = WEXITSTATUS(ws);
    FILE *f = fopen(errp, "r");
    if (f) {
        size_t k = fread(t.err, 1, sizeof t.err - 1, f);
        t.err[k] = 0;
        t.err[strcspn(t.err, "\n")] = 0;
        fclose(f);
    }
    f = fopen(outp, "r");
    if (!f) return t;
    size_t cap = 1 << 16, len = 0;
    t.text = malloc(cap);
    size_t k;
    while ((k = fread(t.text + len, 1, cap - len - 1, f)) > 0) {
        len += k;
        if (cap - len < 2) t.text = realloc(t.text, cap *= 2);
    }
    t.text[len] = 0;
    fclose(f);
    int rows_cap = 1024;
    t.r = malloc(rows_cap * sizeof *t.r);
    t.g = malloc(rows_cap * sizeof *t.g);
    t.se = malloc(rows_cap * sizeof *t.se);
    t.pairs = malloc(rows_cap * sizeof *t.pairs);
    for (char *line = t.text, *next; line && *line; line = next) {
        next = strchr(line, '\n');
        size_t ll = next ? (size_t)(next - line) : strlen(line);
        if (next) next++;
        char buf[4096];
        if (ll >= sizeof buf) continue;
        memcpy(buf, line, ll);
        buf[ll] = 0;
        if (buf[0] == '#') {
            /* "# key: value" with a key without spaces */
            char *colon = buf[1] == ' ' ? strstr(buf + 2, ": ") : NULL;
            size_t kl = colon ? (size_t)(colon - (buf + 2)) : 0;
            if (colon && kl > 0 && kl < 32 && t.nkeys < MAXKEYS && !memchr(buf + 2, ' ', kl)) {
                memcpy(t.key[t.nkeys], buf + 2, kl);
                t.key[t.nkeys][kl] = 0;
                snprintf(t.value[t.nkeys], sizeof t.value[0], "%s", colon + 2);
                t.nkeys++;
            }
            continue;
        }
        if (t.nrows == rows_cap) {
            rows_cap *= 2;
            t.r = realloc(t.r, rows_cap * sizeof *t.r);
            t.g = realloc(t.g, rows_cap * sizeof *t.g);
            t.se = realloc(t.se, rows_cap * sizeof *t.se);
            t.pairs = realloc(t.pairs, rows_cap * sizeof *t.pairs);
        }
        unsigned long long c;
        if (sscanf(buf, "%lf %lf %lf %llu", &t.r[t.nrows], &t.g[t.nrows], &t.se[t.nrows], &c) == 4) {
            t.pairs[t.nrows] = c;
            t.nrows++;
        }
    }
    return t;
}

/* ---- three grains by hand -------------------------------------------- */

/* L = 10 sigma, bins 0.5 sigma, rmax 5 sigma.  A = (1, 1), B = (2.2, 1),
 * C = (9.3, 9.6) in units of sigma (stored unwrapped as (-10.7, 29.6)):
 *   A-B: dx = 1.2, dy = 0                    r = 1.2             bin 2 [1.0, 1.5)
 *   A-C: dx = 8.3 -> -1.7, dy = 8.6 -> -1.4  r = sqrt 4.85 = 2.202  bin 4 [2.0, 2.5)
 *   B-C: dx = 7.1 -> -2.9, dy = -1.4         r = sqrt 10.37 = 3.220 bin 6 [3.0, 3.5)
 * (the last two only through the periodic boundary: in the box they are
 * 8.6 and 7.2 apart).  The second frame is the first moved by (3.3, -7.1):
 * the same distances.  Each pair is counted twice (ordered pairs), so the
 * bins 2, 4, 6 hold 2 per frame, 4 in all, and g_k = 4 / (2 frames * 3 * 2 /
 * L^2 * pi (r_{k+1}^2 - r_k^2)). */
static void test_three(double sigma)
{
    static const double xy[3][2] = {{1, 1}, {2.2, 1}, {-10.7, 29.6}};
    double **p = alloc_frames(2, 3);
    for (int f = 0; f < 2; f++)
        for (int i = 0; i < 3; i++) {
            p[f][3 * i] = sigma * (xy[i][0] + 3.3 * f);
            p[f][3 * i + 1] = sigma * (xy[i][1] - 7.1 * f);
            p[f][3 * i + 2] = sigma * 0.5 * i; /* heights: ignored */
        }
    const double L = 10 * sigma;
    char *path = path_in_dir("three.gfr");
    write_stream(path, L, sigma, 3, 2, p);
    free_frames(p, 2);
    table t = run("--bin", "0.5", path, NULL);
    ok(t.status == 0, "sigma %g: three grains: rdf runs (exit %d: %s)", sigma, t.status, t.err);
    ok(t.nrows == 10, "sigma %g: 10 bins of 0.5 sigma up to L/2 = 5 sigma (%d rows)", sigma, t.nrows);
    if (t.nrows != 10) {
        table_free(&t);
        return;
    }
    static const uint64_t want[10] = {0, 0, 4, 0, 4, 0, 4, 0, 0, 0};
    int counts = 1, centres = 1, gs = 1, errs = 1;
    for (int k = 0; k < 10; k++) {
        counts &= t.pairs[k] == want[k];
        centres &= fabs(t.r[k] - (0.25 + 0.5 * k)) < 1e-14;
        double area = PI * sigma * sigma * (0.25 * (k + 1) * (k + 1) - 0.25 * k * k);
        double g = want[k] / (2.0 * 3 * 2 / (L * L) * area);
        gs &= fabs(t.g[k] - g) <= 1e-13 * g;
        errs &= t.se[k] == 0;
        if (t.pairs[k] != want[k] || fabs(t.g[k] - g) > 1e-13 * g)
            diag("bin %d: pairs %llu (want %llu), g %.17g (want %.17g)", k, (unsigned long long)t.pairs[k],
                 (unsigned long long)want[k], t.g[k], g);
    }
    ok(counts, "sigma %g: pair counts 0 0 4 0 4 0 4 0 0 0 (minimum image across the boundary)", sigma);
    ok(centres, "sigma %g: r is the bin centre in units of sigma", sigma);
    ok(gs, "sigma %g: g = C / (F N (N-1) / L^2 * pi (r2^2 - r1^2)) in every bin", sigma);
    ok(errs, "sigma %g: two frames with the same distances: standard error 0", sigma);
    ok(!strcmp(summary(&t, "grains"), "3") && !strcmp(summary(&t, "frames"), "2") &&
           summary_num(&t, "L") == L && summary_num(&t, "sigma") == sigma && !strcmp(summary(&t, "realisations"), "1"),
       "sigma %g: summary: grains 3, frames 2, L, sigma, realisations 1", sigma);
    /* g-contact: the first bin whose lower edge is >= 1 sigma: [1, 1.5), bin 2 */
    ok(summary_num(&t, "g-contact") == t.g[2] && !strcmp(summary(&t, "g-contact-bin"), "1 1.5") &&
           !strcmp(strchr(summary(&t, "g-contact"), ' ') ? strchr(summary(&t, "g-contact"), ' ') + 1 : "", "0"),
       "sigma %g: g-contact is g of the bin [1, 1.5) (%s; bin %s)", sigma, summary(&t, "g-contact"),
       summary(&t, "g-contact-bin"));
    table_free(&t);
    /* the cell list (3 x 3 cells of 3.33 sigma for rmax 3): the first two pairs */
    t = run("--bin", "0.5", "--rmax", "3.3", "--method", "cells", path, NULL);
    int same = t.status == 0 && t.nrows == 6;
    for (int k = 0; same && k < 6; k++) same &= t.pairs[k] == want[k];
    ok(same && strstr(summary(&t, "pairs-search"), "cell list, 3 x 3"),
       "sigma %g: by a 3 x 3 cell list, rmax 3 sigma: 0 0 4 0 4 0 (exit %d: %s; %s)", sigma, t.status, t.err,
       summary(&t, "pairs-search"));
    table_free(&t);
}

/* ---- pairs exactly on bin edges -------------------------------------- */

/* L = 8, sigma = 1, bins of 0.25 (all exact in binary).  A (0, 0), B (1, 0),
 * C (0, 0.5), D (7, 0), E (4, 0):
 *   A-C 0.5: bin 2 | A-B 1, A-D 1 (through the boundary): bin 4 |
 *   B-C, C-D sqrt 1.25 = 1.118: bin 4 | B-D 2: bin 8 | B-E, D-E 3: bin 12 |
 *   A-E 4 = L/2 = rmax and C-E sqrt 16.25: beyond, not counted.
 * A distance exactly on an edge r_k counts in bin k: [r_k, r_{k+1}). */
static void test_edges(void)
{
    static const double xy[5][2] = {{0, 0}, {1, 0}, {0, 0.5}, {7, 0}, {4, 0}};
    double **p = alloc_frames(1, 5);
    for (int i = 0; i < 5; i++) p[0][3 * i] = xy[i][0], p[0][3 * i + 1] = xy[i][1];
    /* two frames: the second the same, so that the block error exists */
    double *frames[2] = {p[0], p[0]};
    char *path = path_in_dir("edges.gfr");
    write_stream(path, 8, 1, 5, 2, frames);
    free_frames(p, 1);
    uint64_t want[16] = {0};
    want[2] = 2 * 2, want[4] = 2 * 2 * 4, want[8] = 2 * 2, want[12] = 2 * 2 * 2;
    table t = run("--bin", "0.25", path, NULL);
    int same = t.status == 0 && t.nrows == 16;
    for (int k = 0; same && k < 16; k++) same &= t.pairs[k] == want[k];
    ok(same, "distances exactly on bin edges count in the bin they open; r = rmax = L/2 is not counted (exit %d: %s)",
       t.status, t.err);
    table_free(&t);
    t = run("--bin", "0.25", "--rmax", "2", "--method", "cells", path, NULL);
    same = t.status == 0 && t.nrows == 8;
    for (int k = 0; same && k < 8; k++) same &= t.pairs[k] == want[k];
    ok(same, "and by the cell list, rmax 2 (r = 2 = rmax not counted) (exit %d: %s)", t.status, t.err);
    table_free(&t);
}

/* ---- the square lattice ---------------------------------------------- */

/* Pairs of grains at lattice vector (p, q), p, q in -4..5 (the minimum
 * images of a 10 x 10 periodic lattice), per grain, whose distance in
 * units of the spacing falls in bin k of width bw, below nbins bins.
 * Fails the precondition when a distance is within 1e-6 of an edge. */
static int lattice_counts(double bw, int nbins, uint64_t *per_grain)
{
    memset(per_grain, 0, (size_t)nbins * sizeof *per_grain);
    int clear = 1;
    for (int p = -4; p <= 5; p++)
        for (int q = -4; q <= 5; q++) {
            if (!p && !q) continue;
            double u = sqrt((double)(p * p + q * q)) / bw;
            double k = floor(u);
            if (u - k < 1e-6 || k + 1 - u < 1e-6) clear = 0;
            if (k < nbins) per_grain[(int)k]++;
        }
    return clear;
}

static void test_lattice(void)
{
    const double sigma = 0.44, L = 10 * sigma, bw = 0.07;
    const uint32_t n = 100;
    const int nf = 3;
    gt_rng rng;
    gt_rng_seed(&rng, 7);
    double **p = alloc_frames(nf, n);
    for (int f = 0; f < nf; f++) {
        /* a rigid shift of the whole lattice, and each grain unwrapped by a
         * random number of box sides */
        double sx = L * gt_rng_uniform(&rng), sy = L * gt_rng_uniform(&rng);
        for (uint32_t i = 0; i < n; i++) {
            double kx = (double)gt_rng_below(&rng, 7) - 3, ky = (double)gt_rng_below(&rng, 7) - 3;
            p[f][3 * i] = sx + sigma * (i % 10) + kx * L;
            p[f][3 * i + 1] = sy + sigma * (double)(i / 10) + ky * L;
            p[f][3 * i + 2] = 0.3;
        }
    }
    char *path = path_in_dir("lattice.gfr");
    write_stream(path, L, sigma, n, nf, p);
    free_frames(p, nf);

    const int nbins = (int)floor(5 / bw); /* 71 bins: rmax 4.97, below L/2 */
    uint64_t per[128];
    ok(lattice_counts(bw, nbins, per), "precondition: no lattice distance within 1e-6 of a bin edge of width %g", bw);
    ok(per[(int)(1 / bw)] == 4 && per[(int)(sqrt(2) / bw)] == 4 && per[(int)(2 / bw)] == 4 &&
           per[(int)(sqrt(5) / bw)] == 8,
       "lattice sums: 4 neighbours at 1, 4 at sqrt 2, 4 at 2, 8 at sqrt 5");
    struct {
        const char *rmax, *method, *search;
    } runs[] = {{NULL, "auto", "all pairs"}, {"3.3", "cells", "cell list, 3 x 3"},
                {"2.4", "auto", "cell list, 4 x 4"}, {"2.4", "all", "all pairs"}};
    for (size_t r = 0; r < sizeof runs / sizeof *runs; r++) {
        table t = runs[r].rmax ? run("--bin", "0.07", "--rmax", runs[r].rmax, "--method", runs[r].method, path, NULL)
                               : run("--bin", "0.07", path, NULL);
        int nb = runs[r].rmax ? (int)floor(atof(runs[r].rmax) / bw) : nbins;
        ok(t.status == 0 && t.nrows == nb, "lattice, rmax %s, method %s: %d bins (exit %d: %s; %d rows)",
           runs[r].rmax ? runs[r].rmax : "default", runs[r].method, nb, t.status, t.err, t.nrows);
        if (t.status || t.nrows != nb) {
            table_free(&t);
            continue;
        }
        ok(strstr(summary(&t, "pairs-search"), runs[r].search) != NULL, "  by %s (%s)", runs[r].search,
           summary(&t, "pairs-search"));
        int exact = 1, zero = 1, gok = 1, peaks = 0;
        for (int k = 0; k < nb; k++) {
            uint64_t want = per[k] * n * (uint64_t)nf;
            exact &= t.pairs[k] == want;
            if (!per[k]) zero &= t.g[k] == 0 && t.pairs[k] == 0;
            else peaks++;
            double area = PI * sigma * sigma * bw * bw * ((k + 1.0) * (k + 1.0) - (double)k * k);
            double g = (double)want / (nf * n * (n - 1.0) / (L * L) * area);
            gok &= fabs(t.g[k] - g) <= 1e-12 * fmax(g, 1);
            if (t.pairs[k] != want) diag("bin %d [%g, %g): %llu pairs, want %llu", k, k * bw, (k + 1) * bw,
                                         (unsigned long long)t.pairs[k], (unsigned long long)want);
        }
        ok(exact, "  every bin's count equals N F times the lattice sum (%d peak bins)", peaks);
        ok(zero, "  and g = 0 exactly between the peaks");
        ok(gok, "  g of the peaks from the normalisation formula");
        if (!runs[r].rmax) {
            /* g-contact is the first bin starting at or beyond 1: [1.05,
             * 1.12) for bins of 0.07, past the peak at 1 (bin [0.98, 1.05)) */
            ok(summary_num(&t, "g-contact") == t.g[15] && t.g[15] == 0 && t.g[14] > 0,
               "  g-contact is the bin [1.05, 1.12), after the peak: %s (bin %s)", summary(&t, "g-contact"),
               summary(&t, "g-contact-bin"));
        }
        table_free(&t);
    }
}

/* ---- uniform random points: an ideal gas ----------------------------- */

/* Uniform points in the box, unwrapped by random box sides. */
static double **uniform_frames(gt_rng *rng, int nf, uint32_t n, double L)
{
    double **p = alloc_frames(nf, n);
    for (int f = 0; f < nf; f++)
        for (uint32_t i = 0; i < n; i++) {
            p[f][3 * i] = L * (gt_rng_uniform(rng) + (double)gt_rng_below(rng, 5) - 2);
            p[f][3 * i + 1] = L * (gt_rng_uniform(rng) + (double)gt_rng_below(rng, 5) - 2);
            p[f][3 * i + 2] = gt_rng_uniform(rng);
        }
    return p;
}

/* For iid uniform points on a torus the events "pair (i, j) in shell k"
 * are pairwise independent (given x_i, x_j - x_i and x_l - x_i are
 * independent and uniform), so the unordered counts U_k over F frames of
 * M = N (N - 1) / 2 pairs have the mean and covariances of a multinomial
 * with F M trials and probabilities p_k = shell area / L^2 (plus "beyond
 * rmax").  Pearson's X^2 then has mean K - 1 and, summed over independent
 * frames, is close to chi-square with K - 1 degrees of freedom; the
 * threshold is its upper 1e-3 point.  The exact variance of g_k is
 * (1 - p_k) / (F M p_k): the block errors must agree with it. */
static void test_uniform(void)
{
    const double sigma = 0.44, L = 20 * sigma;
    const uint32_t n = 60;
    const int nf = 400;
    gt_rng rng;
    gt_rng_seed(&rng, 2024);
    double **p = uniform_frames(&rng, nf, n, L);
    char *path = path_in_dir("uniform.gfr");
    write_stream(path, L, sigma, n, nf, p);
    table t = run("--bin", "0.1", path, NULL);
    ok(t.status == 0 && t.nrows == 100, "uniform points: 100 bins of 0.1 sigma to 10 sigma (exit %d: %s, %d rows)",
       t.status, t.err, t.nrows);
    if (t.status || t.nrows != 100) {
        table_free(&t);
        free_frames(p, nf);
        return;
    }
    const double M = n * (n - 1.0) / 2, trials = nf * M;
    double x2 = 0, inside = 0, ratio = 0, worst = 0;
    int gform = 1;
    for (int k = 0; k < t.nrows; k++) {
        double rlo = k * 0.1 * sigma, rhi = (k + 1) * 0.1 * sigma;
        double pk = PI * (rhi * rhi - rlo * rlo) / (L * L);
        double u = t.pairs[k] / 2.0, e = trials * pk;
        x2 += (u - e) * (u - e) / e;
        inside += u;
        double g = t.pairs[k] / (nf * n * (n - 1.0) / (L * L) * PI * (rhi * rhi - rlo * rlo));
        gform &= fabs(t.g[k] - g) <= 1e-11 * g;
        double z = fabs(t.g[k] - 1) / sqrt((1 - pk) / (trials * pk));
        if (z > worst) worst = z;
    }
    double pin = PI * (10 * sigma) * (10 * sigma) / (L * L), eout = trials * (1 - pin);
    x2 += (trials - inside - eout) * (trials - inside - eout) / eout;
    double thr = gsl_cdf_chisq_Qinv(1e-3, 100);
    ok(x2 < thr, "ideal gas: Pearson X^2 = %.1f over 101 classes < %.1f, the 1e-3 point of chi2(100)", x2, thr);
    ok(gform, "ideal gas: g is the count over its expectation in every bin");
    diag("largest |g - 1| / exact sd over the bins: %.2f", worst);
    /* the block errors: nb blocks of s frames; E se^2 = (1 - p) / (s nb M p),
     * and (nb - 1) se^2 / E se^2 is about chi2(nb - 1): the mean ratio over
     * 100 bins has sd sqrt(2 / ((nb - 1) 100)) */
    int nb = 0;
    long s = 0;
    sscanf(summary(&t, "error"), "spread of %d blocks of %ld frames", &nb, &s);
    ok(nb >= 10 && nb <= 19 && s >= 1 && nb * s <= nf && (nb + 1) * s > nf,
       "error from %d blocks of %ld frames: 10 to 19 full blocks covering all but < 1 block of %d frames", nb, s,
       nf);
    if (nb >= 2 && s >= 1) {
        for (int k = 0; k < t.nrows; k++) {
            double rlo = k * 0.1 * sigma, rhi = (k + 1) * 0.1 * sigma;
            double pk = PI * (rhi * rhi - rlo * rlo) / (L * L);
            ratio += t.se[k] * t.se[k] / ((1 - pk) / ((double)s * nb * M * pk));
        }
        ratio /= t.nrows;
        double sd = sqrt(2.0 / ((nb - 1) * 100.0));
        ok(fabs(ratio - 1) < 4 * sd, "block se^2 / exact variance averaged over bins: %.3f, 1 within 4 sd (%.3f)",
           ratio, 4 * sd);
    }
    table_free(&t);

    /* --ensemble: four realisations of 100 frames; g is the mean of theirs,
     * the error sd / sqrt 4, the pairs their sum */
    const int R = 4;
    char *paths[4];
    table single[4];
    for (int r = 0; r < R; r++) {
        char name[32];
        snprintf(name, sizeof name, "real%d.gfr", r);
        paths[r] = strdup(path_in_dir(name));
        write_stream(paths[r], L, sigma, n, nf / R, p + r * (nf / R));
        single[r] = run("--bin", "0.1", paths[r], NULL);
    }
    t = run("--bin", "0.1", "--ensemble", paths[0], paths[1], paths[2], paths[3], NULL);
    ok(t.status == 0 && t.nrows == 100 && !strcmp(summary(&t, "realisations"), "4") &&
           !strcmp(summary(&t, "frames"), "400"),
       "--ensemble of 4 realisations runs: realisations 4, frames 400 (exit %d: %s)", t.status, t.err);
    int mean_ok = t.nrows == 100, se_ok = mean_ok, sum_ok = mean_ok;
    for (int k = 0; mean_ok && k < 100; k++) {
        double m = 0, v = 0;
        uint64_t c = 0;
        for (int r = 0; r < R; r++) m += single[r].g[k] / R, c += single[r].pairs[k];
        for (int r = 0; r < R; r++) v += (single[r].g[k] - m) * (single[r].g[k] - m);
        double se = sqrt(v / (R * (R - 1.0)));
        mean_ok &= fabs(t.g[k] - m) <= 1e-13 * m;
        se_ok &= fabs(t.se[k] - se) <= 1e-9 * se + 1e-15;
        sum_ok &= t.pairs[k] == c;
    }
    ok(mean_ok, "--ensemble: g is the mean of the realisations' g");
    ok(se_ok, "--ensemble: stderr is their standard deviation / sqrt(4)");
    ok(sum_ok, "--ensemble: pairs are their sum");
    table_free(&t);
    /* a realisation of another box is refused */
    char *other = path_in_dir("other.gfr");
    write_stream(other, 1.5 * L, sigma, n, 10, p);
    t = run("--bin", "0.1", "--ensemble", paths[0], other, NULL);
    ok(t.status == 1 && strstr(t.err, "differ"), "--ensemble refuses realisations of different L (exit %d: %s)",
       t.status, t.err);
    table_free(&t);
    for (int r = 0; r < R; r++) table_free(&single[r]), free(paths[r]);
    free_frames(p, nf);
}

/* ---- cell list against all pairs ------------------------------------- */

/* Half the grains uniform, the other half each near a partner (a pair at
 * 0.9 to 1.3 sigma, the contacts that matter), and some exactly on cell
 * boundaries, at 0, and within rounding of L. */
static void test_cells_vs_all(void)
{
    const double sigma = 0.44, L = 60 * sigma;
    const uint32_t n = 3000;
    const int nf = 3;
    gt_rng rng;
    gt_rng_seed(&rng, 99);
    double **p = alloc_frames(nf, n);
    for (int f = 0; f < nf; f++)
        for (uint32_t i = 0; i < n; i++) {
            double *q = p[f] + 3 * i;
            if (i % 2 == 0 || i < 40) {
                q[0] = L * gt_rng_uniform(&rng);
                q[1] = L * gt_rng_uniform(&rng);
            } else {
                double a = 2 * PI * gt_rng_uniform(&rng), d = sigma * (0.9 + 0.4 * gt_rng_uniform(&rng));
                q[0] = q[-3] + d * cos(a) + L * ((double)gt_rng_below(&rng, 3) - 1);
                q[1] = q[-2] + d * sin(a);
            }
            q[2] = 0;
        }
    char *path = path_in_dir("clustered.gfr");
    write_stream(path, L, sigma, n, nf, p);
    /* an independent count at rmax 6 sigma, 300 bins of 0.02: the minimum
     * image by rounding, r by the plain square root, bins by the edges;
     * before the grains on cell boundaries come in, whose distances tie
     * with bin edges exactly and could go either way by rounding */
    uint64_t ref[300] = {0};
    const double rcut = 300 * 0.02 * sigma, w = rcut / 300;
    for (int f = 0; f < nf; f++)
        for (uint32_t i = 0; i < n; i++)
            for (uint32_t j = i + 1; j < n; j++) {
                double dx = p[f][3 * i] - p[f][3 * j], dy = p[f][3 * i + 1] - p[f][3 * j + 1];
                dx -= L * round(dx / L);
                dy -= L * round(dy / L);
                double r = sqrt(dx * dx + dy * dy);
                if (r >= rcut) continue;
                int k = (int)(r / w);
                if (k > 0 && r < k * w) k--;
                if (k < 299 && r >= (k + 1) * w) k++;
                ref[k] += 2;
            }
    table t = run("--rmax", "6", path, NULL);
    int equal = t.status == 0 && t.nrows == 300, shown = 0;
    for (int k = 0; t.nrows == 300 && k < 300; k++)
        if (t.pairs[k] != ref[k]) {
            equal = 0;
            if (shown++ < 5)
                diag("bin %d: rdf %llu, here %llu", k, (unsigned long long)t.pairs[k], (unsigned long long)ref[k]);
        }
    ok(equal, "3000 clustered grains, rmax 6 sigma: counts equal a plain O(N^2) count written here (exit %d: %s)",
       t.status, t.err);
    table_free(&t);
    for (int f = 0; f < nf; f++)
        for (uint32_t i = 0; i < 40; i++) {
            /* on boundaries of cells of L/10, L/8 and L/3, at 0 and at L - ulp */
            static const double div[] = {10, 8, 3};
            double *q = p[f] + 3 * i;
            q[0] = L * (double)(i % 11) / div[i % 3];
            q[1] = i % 4 == 0 ? nextafter(L, 0) : i % 4 == 1 ? 0 : i % 4 == 2 ? -1e-300 : L * (double)(i % 7) / div[i % 3];
        }
    path = path_in_dir("cells.gfr");
    write_stream(path, L, sigma, n, nf, p);
    free_frames(p, nf);
    static const char *rmax[] = {"6", "7.5", "19.9", "2.5"};
    for (size_t r = 0; r < sizeof rmax / sizeof *rmax; r++) {
        table c = run("--rmax", rmax[r], "--method", "cells", path, NULL);
        table a = run("--rmax", rmax[r], "--method", "all", path, NULL);
        int same = c.status == 0 && a.status == 0 && c.nrows == a.nrows && c.nrows > 0;
        uint64_t total = 0;
        for (int k = 0; same && k < c.nrows; k++) {
            same &= c.pairs[k] == a.pairs[k] && c.g[k] == a.g[k] && c.se[k] == a.se[k];
            total += c.pairs[k];
        }
        ok(same, "rmax %s sigma: the cell list (%s) counts exactly what all pairs count (%llu pairs; exit %d %d %s%s)",
           rmax[r], summary(&c, "pairs-search"), (unsigned long long)total, c.status, a.status, c.err, a.err);
        table_free(&c);
        table_free(&a);
    }
}

/* ---- rmax and L/2 ---------------------------------------------------- */

static void test_rmax(void)
{
    char *path = path_in_dir("lattice.gfr"); /* L = 10 sigma */
    table t = run("--rmax", "5.0001", path, NULL);
    ok(t.status == 2 && strstr(t.err, "L/(2 sigma)"), "rmax beyond L/2 is refused (exit %d: %s)", t.status, t.err);
    table_free(&t);
    t = run("--rmax", "5", "--bin", "0.1", path, NULL);
    ok(t.status == 0 && t.nrows == 50 && fabs(summary_num(&t, "rmax") - 5) < 1e-12,
       "rmax = L/2 is accepted: 50 bins to 5 sigma (exit %d: %s; rmax %s)", t.status, t.err, summary(&t, "rmax"));
    table_free(&t);
    t = run("--rmax", "3.4", "--method", "cells", path, NULL);
    ok(t.status == 2 && strstr(t.err, "L/3"), "--method cells with fewer than 3 cells is refused (exit %d: %s)",
       t.status, t.err);
    table_free(&t);
}

int main(void)
{
    int st = tap_tool_and_dir("rdf", tool, sizeof tool, dir, sizeof dir);
    if (st) return st < 0;
    test_three(1.0);
    test_three(0.44);
    test_edges();
    test_lattice();
    test_uniform();
    test_cells_vs_all();
    test_rmax();
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd)) diag("could not remove %s", dir);
    return done();
}

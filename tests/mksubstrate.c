/* mksubstrate.c -- what mksubstrate promises about the centres it writes,
 * checked on its output stream with code independent of the tool's:
 *  - the paper's floor (16 cm, 4100, dmin 0.2) is made (its time is a note;
 *    make bench measures it),
 *    the count asked for, every centre in [0, L), no two closer than dmin by
 *    a plain O(N^2) minimum-image loop, the scene keys the simulator reads;
 *  - the same seed gives the same centres, another seed others;
 *  - the statistics are RSA: the pair correlation is flat beyond 3 dmin, and
 *    the distribution of pair distances and nearest-neighbour distances
 *    equals that of a naive RSA written here (uniform throws over the whole
 *    box, overlap test by a cell list), at the paper's coverage and nearer
 *    jamming, where the tool's refinement is at work;
 *  - at saturation it stops and says how many it placed, and that many is
 *    really maximal: no point of the box is left farther than dmin from
 *    every centre (checked exactly through the circle intersections).
 * Command-line errors are checked in mksubstrate.sh. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "gframe.h"
#include "gt_rng.h"
#include "tap.h"

#define PI 3.14159265358979323846

static char tool[4096], dir[4096];

typedef struct {
    int status;       /* exit status, or -1 when killed by a signal */
    double seconds;   /* wall time */
    char err[1024];   /* what it wrote on stderr */
} result;

/* Run mksubstrate with the NULL-terminated arguments; stdout goes to
 * /dev/null.  An alarm kills a run that hangs. */
static result run(const char *arg, ...)
{
    const char *argv[32];
    int argc = 0;
    argv[argc++] = tool;
    va_list ap;
    va_start(ap, arg);
    for (const char *a = arg; a && argc < 31; a = va_arg(ap, const char *)) argv[argc++] = a;
    va_end(ap);
    argv[argc] = NULL;
    result r = {.status = -1};
    char errpath[4200];
    snprintf(errpath, sizeof errpath, "%s/stderr", dir);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    pid_t pid = fork();
    if (pid == 0) {
        int e = open(errpath, O_WRONLY | O_CREAT | O_TRUNC, 0644), o = open("/dev/null", O_WRONLY);
        if (e < 0 || o < 0) _exit(127);
        dup2(e, 2);
        dup2(o, 1);
        alarm(30);
        execv(tool, (char *const *)argv);
        _exit(127);
    }
    int ws = 0;
    if (pid > 0) waitpid(pid, &ws, 0);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    r.seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    if (pid > 0 && WIFEXITED(ws)) r.status = WEXITSTATUS(ws);
    FILE *f = fopen(errpath, "r");
    if (f) {
        size_t n = fread(r.err, 1, sizeof r.err - 1, f);
        r.err[n] = 0;
        fclose(f);
    }
    return r;
}

typedef struct {
    uint32_t n;
    double *xy;
    gf_scene *scene;
    int frames; /* frames found after the substrate (there should be none) */
} substrate;

static int load(const char *path, substrate *s)
{
    memset(s, 0, sizeof *s);
    gf_reader *r = NULL;
    const char *paths[] = {path};
    int rc = gf_reader_open(&r, paths, 1);
    if (!rc) {
        const double *xy;
        s->n = gf_reader_substrate(r, &xy);
        s->xy = malloc((s->n ? s->n : 1) * 2 * sizeof *s->xy);
        if (s->n) memcpy(s->xy, xy, s->n * 2 * sizeof *xy);
        s->scene = gf_scene_dup(gf_reader_scene(r));
        gf_frame f;
        while ((rc = gf_reader_next_frame(r, &f)) == GF_OK) s->frames++;
        if (rc == GF_END) rc = GF_OK;
    }
    if (r) gf_reader_close(r);
    return rc;
}

static void unload(substrate *s)
{
    free(s->xy);
    gf_scene_free(s->scene);
}

static double wrap(double dx, double L) { return dx - L * round(dx / L); }

/* Smallest minimum-image distance over all pairs: the plain O(N^2) loop. */
static double min_distance(const double *xy, uint32_t n, double L)
{
    double best = INFINITY;
    for (uint32_t i = 0; i < n; i++)
        for (uint32_t j = i + 1; j < n; j++) {
            double dx = wrap(xy[2 * i] - xy[2 * j], L), dy = wrap(xy[2 * i + 1] - xy[2 * j + 1], L);
            double r2 = dx * dx + dy * dy;
            if (r2 < best) best = r2;
        }
    return sqrt(best);
}

/* Pairs with distance in [lo, hi), O(N^2). */
static long pairs_between(const double *xy, uint32_t n, double L, double lo, double hi)
{
    long c = 0;
    for (uint32_t i = 0; i < n; i++)
        for (uint32_t j = i + 1; j < n; j++) {
            double dx = wrap(xy[2 * i] - xy[2 * j], L), dy = wrap(xy[2 * i + 1] - xy[2 * j + 1], L);
            double r2 = dx * dx + dy * dy;
            c += r2 >= lo * lo && r2 < hi * hi;
        }
    return c;
}

static int scene_is(const gf_scene *s, const char *key, const char *want)
{
    const char *v = gf_scene_get(s, key);
    return v && !strcmp(v, want);
}

static int scene_num_is(const gf_scene *s, const char *key, double want)
{
    double v;
    return gf_scene_get_double(s, key, &v) == GF_OK && v == want;
}

static char *path_in_dir(const char *name)
{
    static char buf[8][4200];
    static int k;
    char *b = buf[k++ % 8];
    snprintf(b, sizeof buf[0], "%s/%s", dir, name);
    return b;
}

/* ---- the paper's floor ------------------------------------------------- */

static void test_paper(void)
{
    const char *out = path_in_dir("paper.gfr");
    result r = run("--seed", "1", "-o", out, NULL);
    ok(r.status == 0, "the paper's floor (L 16, n 4100, d 0.2, dmin 0.2) is made (exit %d: %s)", r.status, r.err);
    diag("made in %.3f s (its speed is measured by make bench)", r.seconds);
    ok(!strncmp(r.err, "mksubstrate: 4100 scatterers", 28), "a one-line summary on stderr: %.*s",
       (int)strcspn(r.err, "\n"), r.err);
    substrate s;
    int rc = load(out, &s);
    ok(rc == GF_OK, "the output is a sound stream (%s)", gf_strerror(rc));
    if (rc) return;
    ok(s.n == 4100, "it holds 4100 centres (%u)", s.n);
    ok(s.frames == 0, "and no frames (%d)", s.frames);
    int inside = 1;
    for (uint32_t i = 0; i < 2 * s.n; i++) inside &= s.xy[i] >= 0 && s.xy[i] < 16;
    ok(inside, "every centre lies in [0, 16)");
    double dm = min_distance(s.xy, s.n, 16);
    ok(dm >= 0.2 - 1e-12, "no two centres closer than dmin 0.2 (periodic images included): minimum %.15f", dm);

    const gf_scene *sc = s.scene;
    ok(scene_num_is(sc, "L", 16) && scene_is(sc, "n-scatterers", "4100") &&
           scene_num_is(sc, "scatterer-diameter", 0.2) && scene_num_is(sc, "dmin", 0.2),
       "scene: L = 16, n-scatterers = 4100, scatterer-diameter = 0.2, dmin = 0.2");
    ok(scene_is(sc, "seed", "1") && scene_is(sc, "rng", "xoshiro256**") && gf_scene_get(sc, "method"),
       "scene: seed = 1, rng = xoshiro256**, method = %s", gf_scene_get(sc, "method"));
    ok(gf_scene_history_count(sc) == 1 && !strncmp(gf_scene_history(sc, 0), "mksubstrate ", 12),
       "one history line, by mksubstrate: %s", gf_scene_history_count(sc) ? gf_scene_history(sc, 0) : "(none)");
    double phi = s.n * PI * 0.2 * 0.2 / (4 * 16 * 16);
    ok(fabs(phi - 0.503) < 5e-4, "coverage phi_hs = N pi d^2 / (4 L^2) = %.4f, the paper's 0.503", phi);

    /* Beyond 3 dmin the pair correlation of RSA at this density is flat
     * within about 1 %: the pairs in [3, 4) dmin number N (N - 1) / 2 times
     * the annulus' share of the box, within 5 standard deviations of the
     * Poisson noise of that count (about 3 %). */
    long c = pairs_between(s.xy, s.n, 16, 0.6, 0.8);
    double expect = 0.5 * s.n * (s.n - 1.0) * PI * (0.8 * 0.8 - 0.6 * 0.6) / (16 * 16);
    ok(fabs(c - expect) < 5 * sqrt(expect), "pair correlation flat in [3, 4) dmin: %ld pairs, %.0f +- %.0f expected", c,
       expect, sqrt(expect));
    unload(&s);
}

/* ---- seeds ------------------------------------------------------------- */

static void test_seeds(void)
{
    const char *a = path_in_dir("seed7a.gfr"), *b = path_in_dir("seed7b.gfr"), *c = path_in_dir("seed8.gfr");
    result ra = run("--seed", "7", "-q", "-o", a, NULL);
    result rb = run("--seed", "7", "-q", "-o", b, NULL);
    result rc = run("--seed", "8", "-q", "-o", c, NULL);
    ok(ra.status == 0 && rb.status == 0 && rc.status == 0, "three runs with seeds 7, 7, 8");
    ok(!ra.err[0], "--quiet writes nothing on stderr ('%s')", ra.err);
    substrate sa, sb, sc;
    if (load(a, &sa) || load(b, &sb) || load(c, &sc)) {
        ok(0, "the outputs are readable");
        return;
    }
    ok(sa.n == sb.n && !memcmp(sa.xy, sb.xy, 2 * sa.n * sizeof *sa.xy),
       "the same seed gives bit-identical centres");
    uint32_t differ = 0;
    for (uint32_t i = 0; i < sa.n && i < sc.n; i++) differ += sa.xy[2 * i] != sc.xy[2 * i];
    ok(differ > sa.n / 2, "seed 8 gives other centres (%u of %u differ)", differ, sa.n);
    ok(scene_is(sa.scene, "seed", "7") && scene_is(sc.scene, "seed", "8"), "the seed is recorded in the scene");
    unload(&sa);
    unload(&sb);
    unload(&sc);
}

/* ---- other parameters -------------------------------------------------- */

static void test_options(void)
{
    /* --phi: n = round(phi 4 L^2 / (pi d^2)) */
    const char *out = path_in_dir("phi.gfr");
    result r = run("--phi", "0.4", "--L", "10", "--diameter", "0.25", "--dmin", "0.25", "-q", "-o", out, NULL);
    substrate s;
    long want = lround(0.4 * 4 * 100 / (PI * 0.25 * 0.25));
    char wants[32];
    snprintf(wants, sizeof wants, "%ld", want);
    int rc = r.status == 0 ? load(out, &s) : -1;
    ok(rc == 0 && s.n == (uint32_t)want && scene_is(s.scene, "n-scatterers", wants),
       "--phi 0.4 --L 10 --diameter 0.25 gives n = round(0.4 * 4 * 100 / (pi 0.0625)) = %ld (exit %d %s)", want,
       r.status, r.err);
    if (!rc) unload(&s);

    /* dmin above the diameter: the distance that counts is dmin */
    out = path_in_dir("dmin.gfr");
    r = run("--n", "2500", "--dmin", "0.25", "--diameter", "0.2", "-q", "-o", out, NULL);
    rc = r.status == 0 ? load(out, &s) : -1;
    ok(rc == 0 && s.n == 2500, "--dmin 0.25 --diameter 0.2 --n 2500 (exit %d %s)", r.status, r.err);
    if (rc) return;
    double dm = min_distance(s.xy, s.n, 16);
    ok(dm >= 0.25 - 1e-12 && scene_num_is(s.scene, "dmin", 0.25) && scene_num_is(s.scene, "scatterer-diameter", 0.2),
       "centres at least dmin 0.25 apart (minimum %.15f), both recorded", dm);
    unload(&s);

    /* the smallest legal box: dmin just below L/2 */
    out = path_in_dir("tiny.gfr");
    r = run("--L", "0.41", "--n", "2", "-q", "-o", out, NULL);
    rc = r.status == 0 ? load(out, &s) : -1;
    ok(rc == 0 && s.n == 2 && min_distance(s.xy, 2, 0.41) >= 0.2 - 1e-12,
       "a box of 0.41 cm takes 2 centres at least 0.2 apart (exit %d %s)", r.status, r.err);
    if (!rc) unload(&s);

    /* no centres at all */
    out = path_in_dir("empty.gfr");
    r = run("--n", "0", "-q", "-o", out, NULL);
    rc = r.status == 0 ? load(out, &s) : -1;
    ok(rc == 0 && s.n == 0, "--n 0 writes an empty substrate (exit %d %s)", r.status, r.err);
    if (!rc) unload(&s);
}

/* ---- the statistics are those of RSA ----------------------------------- */

/* Naive RSA: throws uniform over the whole box, a throw kept when it
 * overlaps no centre, found through a cell list of side >= d.  Slow near
 * jamming, simple, and sharing no code with the tool. */
static void naive_rsa(double *xy, uint32_t n, double L, double d, gt_rng *g)
{
    int m = (int)floor(L / d);
    double cs = L / m;
    int *head = malloc(sizeof *head * (size_t)m * m), *next = malloc(sizeof *next * n);
    for (int i = 0; i < m * m; i++) head[i] = -1;
    for (uint32_t k = 0; k < n;) {
        double x = L * gt_rng_uniform(g), y = L * gt_rng_uniform(g);
        int cx = (int)(x / cs), cy = (int)(y / cs), bad = 0;
        if (cx >= m) cx = m - 1;
        if (cy >= m) cy = m - 1;
        for (int j = -1; j <= 1 && !bad; j++)
            for (int i = -1; i <= 1 && !bad; i++)
                for (int q = head[((cy + j + m) % m) * m + (cx + i + m) % m]; q >= 0 && !bad; q = next[q]) {
                    double dx = wrap(x - xy[2 * q], L), dy = wrap(y - xy[2 * q + 1], L);
                    bad = dx * dx + dy * dy < d * d;
                }
        if (bad) continue;
        xy[2 * k] = x;
        xy[2 * k + 1] = y;
        next[k] = head[cy * m + cx];
        head[cy * m + cx] = (int)k;
        k++;
    }
    free(head);
    free(next);
}

#define NBIN 10   /* pair distances r / d in [1, 2), bins of 0.1 */
#define NSTAT (NBIN + 1)

/* Statistics of one configuration: pair counts per bin of r / d in [1, 2)
 * and the mean nearest-neighbour distance / d, capped at 2 (pairs found
 * through a cell list of side >= 2d; L >= 6d). */
static void stats(const double *xy, uint32_t n, double L, double d, double out[NSTAT])
{
    int m = (int)floor(L / (2 * d));
    double cs = L / m;
    int *head = malloc(sizeof *head * (size_t)m * m), *next = malloc(sizeof *next * n);
    double *nn = malloc(n * sizeof *nn);
    for (int i = 0; i < m * m; i++) head[i] = -1;
    for (uint32_t k = 0; k < n; k++) {
        int c = ((int)(xy[2 * k + 1] / cs) % m) * m + (int)(xy[2 * k] / cs) % m;
        next[k] = head[c];
        head[c] = (int)k;
        nn[k] = 2;
    }
    for (int b = 0; b < NSTAT; b++) out[b] = 0;
    for (uint32_t i = 0; i < n; i++) {
        int cx = (int)(xy[2 * i] / cs) % m, cy = (int)(xy[2 * i + 1] / cs) % m;
        for (int jy = -1; jy <= 1; jy++)
            for (int jx = -1; jx <= 1; jx++)
                for (int j = head[((cy + jy + m) % m) * m + (cx + jx + m) % m]; j >= 0; j = next[j]) {
                    if ((uint32_t)j <= i) continue;
                    double dx = wrap(xy[2 * i] - xy[2 * j], L), dy = wrap(xy[2 * i + 1] - xy[2 * j + 1], L);
                    double r = sqrt(dx * dx + dy * dy) / d;
                    if (r < nn[i]) nn[i] = r;
                    if (r < nn[j]) nn[j] = r;
                    int b = (int)floor((r - 1) * NBIN);
                    if (b >= 0 && b < NBIN) out[b]++;
                }
    }
    for (uint32_t i = 0; i < n; i++) out[NBIN] += nn[i] / n;
    free(head);
    free(next);
    free(nn);
}

/* Compare the tool's and naive RSA's statistics over K configurations each:
 * for every statistic, the difference of the two means over its standard
 * error (Welch: sqrt(var1 / K + var2 / K), from the spread between
 * configurations) must stay below 5. */
static void compare_with_naive(double L, uint32_t n, int K)
{
    const double d = 0.2;
    double sum[2][NSTAT] = {{0}}, sum2[2][NSTAT] = {{0}}, st[NSTAT];
    double *xy = malloc(2 * n * sizeof *xy);
    gt_rng g;
    gt_rng_seed(&g, 0x5eed);
    char Ls[32], ns[32], seed[32];
    snprintf(Ls, sizeof Ls, "%g", L);
    snprintf(ns, sizeof ns, "%u", n);
    int failed = 0, maxlevel = 0;
    for (int k = 0; k < K && !failed; k++) {
        snprintf(seed, sizeof seed, "%d", 1000 + k);
        const char *out = path_in_dir("stat.gfr");
        result r = run("--L", Ls, "--n", ns, "--seed", seed, "-o", out, NULL);
        const char *lev = strstr(r.err, "refinement level ");
        if (lev && atoi(lev + 17) > maxlevel) maxlevel = atoi(lev + 17);
        substrate s;
        if (r.status || load(out, &s) || s.n != n) {
            failed = 1;
            break;
        }
        stats(s.xy, n, L, d, st);
        for (int b = 0; b < NSTAT; b++) sum[0][b] += st[b], sum2[0][b] += st[b] * st[b];
        unload(&s);
        naive_rsa(xy, n, L, d, &g);
        stats(xy, n, L, d, st);
        for (int b = 0; b < NSTAT; b++) sum[1][b] += st[b], sum2[1][b] += st[b] * st[b];
    }
    free(xy);
    double cov = n * PI * d * d / (4 * L * L);
    if (failed) {
        ok(0, "coverage %.3f: %d configurations from mksubstrate", cov, K);
        return;
    }
    double worst = 0;
    int worst_b = 0;
    for (int b = 0; b < NSTAT; b++) {
        double m[2], v[2];
        for (int t = 0; t < 2; t++) {
            m[t] = sum[t][b] / K;
            v[t] = (sum2[t][b] - K * m[t] * m[t]) / (K - 1);
        }
        double z = fabs(m[0] - m[1]) / sqrt(v[0] / K + v[1] / K + 1e-300);
        if (z > worst) worst = z, worst_b = b;
        if (b == 0)
            diag("coverage %.3f, r/d in [1, 1.1): %.1f pairs per configuration (tool), %.1f (naive RSA)", cov,
                 m[0], m[1]);
        if (b == NBIN)
            diag("coverage %.3f, mean nearest-neighbour distance / d (capped at 2): %.5f (tool), %.5f (naive RSA)", cov, m[0],
                 m[1]);
    }
    ok(maxlevel >= 1, "coverage %.3f: the tool refined its squares (to level %d), so the comparison covers that", cov,
       maxlevel);
    ok(worst < 5,
       "coverage %.3f: pair distances (10 bins of r/d in [1, 2)) and nearest-neighbour distance agree with naive "
       "RSA over %d configurations (largest difference %.2f standard errors, %s)",
       cov, K, worst, worst_b == NBIN ? "nearest neighbour" : "a pair bin");
}

/* ---- saturation -------------------------------------------------------- */

/* Is any point of the box farther than d from every centre?  The available
 * set, if not empty, has a corner where two exclusion circles cross outside
 * every other disk (it cannot be bounded by one circle alone, and there is no
 * box boundary), so checking those crossings is exact.  Returns the number of
 * uncovered crossings. */
static long uncovered_crossings(const double *xy, uint32_t n, double L, double d)
{
    int m = (int)floor(L / (2 * d)); /* cells of side >= 2d */
    if (m < 3) m = 1;
    double cs = L / m;
    int *head = malloc(sizeof *head * (size_t)m * m), *next = malloc(sizeof *next * n);
    for (int i = 0; i < m * m; i++) head[i] = -1;
    for (uint32_t k = 0; k < n; k++) {
        int c = ((int)(xy[2 * k + 1] / cs) % m) * m + (int)(xy[2 * k] / cs) % m;
        next[k] = head[c];
        head[c] = (int)k;
    }
    long bad = 0;
    int span = m >= 3 ? 1 : 0;
    for (uint32_t i = 0; i < n; i++) {
        int cx = (int)(xy[2 * i] / cs) % m, cy = (int)(xy[2 * i + 1] / cs) % m;
        for (int jy = -span; jy <= span; jy++)
            for (int jx = -span; jx <= span; jx++)
                for (int j = head[((cy + jy + m) % m) * m + (cx + jx + m) % m]; j >= 0; j = next[j]) {
                    if ((uint32_t)j <= i) continue;
                    double dx = wrap(xy[2 * j] - xy[2 * i], L), dy = wrap(xy[2 * j + 1] - xy[2 * i + 1], L);
                    double r2 = dx * dx + dy * dy;
                    if (r2 >= 4 * d * d) continue;
                    double r = sqrt(r2), h = sqrt(d * d - r2 / 4);
                    for (int sgn = -1; sgn <= 1; sgn += 2) {
                        double px = xy[2 * i] + dx / 2 - sgn * h * dy / r, py = xy[2 * i + 1] + dy / 2 + sgn * h * dx / r;
                        px -= L * floor(px / L);
                        py -= L * floor(py / L);
                        int qx = (int)(px / cs) % m, qy = (int)(py / cs) % m, covered = 0;
                        for (int ky = -span; ky <= span && !covered; ky++)
                            for (int kx = -span; kx <= span && !covered; kx++)
                                for (int k = head[((qy + ky + m) % m) * m + (qx + kx + m) % m]; k >= 0; k = next[k]) {
                                    if ((uint32_t)k == i || k == j) continue;
                                    double ex = wrap(px - xy[2 * k], L), ey = wrap(py - xy[2 * k + 1], L);
                                    if (ex * ex + ey * ey < d * d) {
                                        covered = 1;
                                        break;
                                    }
                                }
                        bad += !covered;
                    }
                }
    }
    free(head);
    free(next);
    return bad;
}

static void test_saturation(void)
{
    /* 4457 = floor(0.547 * 4 * 16^2 / (pi 0.2^2)): allowed, but a 16 cm box
     * jams a little below the large-box limit, and seed 1 does */
    const char *out = path_in_dir("sat.gfr");
    result r = run("--n", "4457", "--seed", "1", "-o", out, NULL);
    unsigned placed = 0, of = 0;
    int said = sscanf(r.err, "mksubstrate: saturated: placed %u of %u", &placed, &of) == 2;
    ok(r.status == 1 && said && of == 4457 && placed < 4457,
       "--n 4457 with seed 1 saturates: exit %d, '%.*s'", r.status, (int)strcspn(r.err, "\n"), r.err);
    diag("saturation found in %.3f s", r.seconds);
    ok(!strchr(r.err, '\n') || !strchr(r.err, '\n')[1], "the message is one line");
    ok(access(out, F_OK) != 0, "no output file is left behind");
    if (!said) return;

    /* The same seed asked for exactly that many draws the same numbers up to
     * the last centre: its output is the saturated configuration. */
    char ns[32];
    snprintf(ns, sizeof ns, "%u", placed);
    r = run("--n", ns, "--seed", "1", "-q", "-o", out, NULL);
    substrate s;
    int rc = r.status == 0 ? load(out, &s) : -1;
    ok(rc == 0 && s.n == placed, "--n %u with seed 1 succeeds (exit %d %s)", placed, r.status, r.err);
    if (rc) return;
    long holes = uncovered_crossings(s.xy, s.n, 16, 0.2);
    double cov = s.n * PI * 0.04 / (4 * 256);
    ok(holes == 0, "and is maximal: no room left for another centre (%ld uncovered circle crossings)", holes);
    ok(cov > 0.53 && cov < 0.56, "at coverage %.4f, near the jamming limit 0.547", cov);
    unload(&s);
}

int main(void)
{
    int st = tap_tool_and_dir("mksubstrate", tool, sizeof tool, dir, sizeof dir);
    if (st) return st < 0;
    test_paper();
    test_seeds();
    test_options();
    compare_with_naive(8, 1025, 60); /* the paper's coverage 0.503 */
    compare_with_naive(8, 1080, 40); /* 0.530, nearer jamming */
    test_saturation();
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd)) diag("could not remove %s", dir);
    return done();
}

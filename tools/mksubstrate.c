/* mksubstrate -- random non-overlapping scatterer centres for the rough floor.
 *
 * Writes a substrate stream (scene, SUBS record, no frames, end record): N
 * points in the periodic L x L square, no two (periodic images included)
 * closer than dmin, by random sequential addition (RSA): each new centre is
 * uniform over the area still available.  The paper's floor (4100 centres,
 * dmin 0.2 cm in 16 cm, phi_hs = 0.503) is close to the RSA jamming coverage
 * 0.547: naive RSA (throw anywhere, reject overlaps) needs about 60 throws
 * per centre there, and without bound as the coverage nears 0.547.
 *
 * Method, after maximal Poisson-disk sampling (Ebeida et al., ACM Trans.
 * Graph. 30, 49, 2011):
 *  - a grid of m x m cells of side s = L/m < dmin/sqrt(2): a cell holds at
 *    most one centre (its diagonal is shorter than dmin), so an overlap test
 *    reads the 5 x 5 block of cells around a point;
 *  - throws go to a list of "active" squares, all of one side a = s/2^level,
 *    whose union contains every point still available.  A throw picks an
 *    active square uniformly and a point uniformly in it; the point is taken
 *    if it overlaps no centre.  Since the squares are disjoint and of equal
 *    area, each throw is uniform over their union, so a taken point is
 *    uniform over the available area: exactly RSA, whatever the list holds;
 *  - a square is dropped when it holds nothing available: its cell holds a
 *    centre, or one exclusion disk (radius dmin) contains its farthest corner.
 *    This is checked after every rejected throw;
 *  - when a round of throws (as many as there are active squares) succeeds
 *    less than ACCEPT_MIN of the time, every square splits into four and
 *    covered children are dropped, which keeps the success rate up.
 * Work and memory are linear in the area (in the number of cells).
 *
 * Known limits: at most MAX_LEVEL refinements (squares down to s/65536, about
 * 2e-6 cm for the paper).  If a round at that level finds nothing, the tiny
 * remnants (total area below the count of squares times a^2) are taken as
 * filled: saturation is then declared up to voids of that size.  At most
 * MAX_CELLS grid cells (L/dmin up to about 8000).
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "gframe.h"
#include "gt_rng.h"
#include "gtool.h"

/* The paper's floor: section "Simulation" of Perera-Burgos et al. */
#define PAPER_L 16          /* side of the periodic box, cm */
#define PAPER_N_HS 4100     /* number of hemispheres N_hs */
#define PAPER_SIGMA_HS 0.2  /* hemisphere diameter sigma_hs, cm */
#define PAPER_D_M 0.2       /* minimum centre distance d_m, cm (phi_hs = 0.503) */

/* The RSA jamming (saturation) coverage of hard disks, N pi d^2 / (4 L^2)
 * with d the exclusion diameter, in a large box: 0.547 (Feder 1980;
 * Hinrichsen, Feder and Jossang 1986).  A small periodic box jams a little
 * lower (about 0.545 at L = 80 d), never much higher. */
#define RSA_JAMMING 0.547

#define ACCEPT_MIN 0.3      /* refine when a round succeeds less often than this */
#define MAX_LEVEL 16        /* square offsets in a cell fit in 16 bits */
#define MAX_CELLS (1u << 27)
#define REACH 2             /* cells either side an exclusion disk can reach:
                               dmin / s < sqrt(2) + dmin / L < 2 */


#define XSTR(x) STR(x)
#define STR(x) #x

static const gt_param params[] = {
    {"L", GT_NUM, XSTR(PAPER_L), "cm", "side of the periodic square box", 0},
    {"n", GT_INT, XSTR(PAPER_N_HS), "", "number of scatterers (or give --phi)", 0},
    {"phi", GT_NUM, NULL, "", "coverage n pi diameter^2 / (4 L^2) instead of --n", 0},
    {"diameter", GT_NUM, XSTR(PAPER_SIGMA_HS), "cm", "scatterer (hemisphere) diameter", 0},
    {"dmin", GT_NUM, XSTR(PAPER_D_M), "cm", "minimum centre distance, periodic images included", 0},
    {"seed", GT_INT, "1", "", "seed of the random numbers (xoshiro256**)", 0},
    {"output", GT_STR, "-", "", "output stream file", 'o'},
    {"quiet", GT_FLAG, NULL, "", "no summary line on standard error", 'q'},
    {NULL}};

static const gt_tool tool = {
    "mksubstrate", "[OPTION...]",
    "Write a substrate stream: random non-overlapping scatterer centres in the periodic "
    "L x L box, no two closer than dmin, by unbiased random sequential addition.",
    params, 0};

/* An active square: its grid cell and its offset in the cell, in units of
 * the current square side. */
typedef struct {
    uint32_t cell;
    uint16_t ox, oy;
} square;

typedef struct {
    double L, d, d2; /* box side, minimum distance and its square */
    double s;        /* cell side */
    uint32_t m;      /* cells per side */
    double *grid;    /* the centre in each cell, x y per cell, x = -1 if none
                        (coordinates in the cell, not an index into xy: one
                        memory access fewer per neighbour) */
    double *xy;      /* centres x0 y0 x1 y1 ... in order of placement */
    uint32_t placed, want;
    square *act;     /* active squares */
    size_t nact;
    int level;       /* squares have side a = s / 2^level */
    double a;
    uint64_t throws;
    gt_rng rng;
} rsa;

/* Minimum image of a difference of two coordinates in [0, L). */
static double wrap_delta(double dx, double L)
{
    if (dx > L / 2) return dx - L;
    if (dx < -L / 2) return dx + L;
    return dx;
}

/* Lower-left corner of a square. */
static void origin(const rsa *r, square q, double *x0, double *y0)
{
    *x0 = (double)(q.cell % r->m) * r->s + q.ox * r->a;
    *y0 = (double)(q.cell / r->m) * r->s + q.oy * r->a;
}

/* The 2 REACH + 1 columns and rows (times m) of the block of cells around
 * cell c, periodic (m >= 3 > REACH, so one wrap is enough). */
#define BLOCK (2 * REACH + 1)
static void block(const rsa *r, uint32_t c, uint32_t col[BLOCK], uint32_t row[BLOCK])
{
    long m = r->m, cx = c % r->m, cy = c / r->m;
    for (int i = 0; i < BLOCK; i++) {
        long x = cx + i - REACH, y = cy + i - REACH;
        x += x < 0 ? m : x >= m ? -m : 0;
        y += y < 0 ? m : y >= m ? -m : 0;
        col[i] = (uint32_t)x;
        row[i] = (uint32_t)(y * m);
    }
}

/* Does (x, y), a point of cell c, lie closer than dmin to a centre? */
static int overlaps(const rsa *r, double x, double y, uint32_t c)
{
    uint32_t col[BLOCK], row[BLOCK];
    block(r, c, col, row);
    for (int j = 0; j < BLOCK; j++)
        for (int i = 0; i < BLOCK; i++) {
            const double *p = &r->grid[2 * (size_t)(row[j] + col[i])];
            if (p[0] < 0) continue;
            double dx = wrap_delta(x - p[0], r->L), dy = wrap_delta(y - p[1], r->L);
            if (dx * dx + dy * dy < r->d2) return 1;
        }
    return 0;
}

/* Is nothing of the square available: its cell holds a centre, or one
 * exclusion disk holds its farthest corner (hence, being convex, all of it)?
 * The disk's image is the one nearest the square's centre: a covering image
 * is within dmin of it, any other at least L - dmin > dmin away. */
static int covered(const rsa *r, square q)
{
    if (r->grid[2 * q.cell] >= 0) return 1;
    double x0, y0, h = r->a / 2;
    origin(r, q, &x0, &y0);
    double xc = x0 + h, yc = y0 + h;
    uint32_t col[BLOCK], row[BLOCK];
    block(r, q.cell, col, row);
    for (int j = 0; j < BLOCK; j++)
        for (int i = 0; i < BLOCK; i++) {
            const double *p = &r->grid[2 * (size_t)(row[j] + col[i])];
            if (p[0] < 0) continue;
            double dx = fabs(wrap_delta(xc - p[0], r->L)) + h;
            double dy = fabs(wrap_delta(yc - p[1], r->L)) + h;
            if (dx * dx + dy * dy < r->d2) return 1;
        }
    return 0;
}

/* Split every active square into four; keep the children not covered. */
static void refine(rsa *r)
{
    square *next = malloc((r->nact ? 4 * r->nact : 1) * sizeof *next);
    if (!next) gt_die("out of memory (%zu active squares)", 4 * r->nact);
    r->level++;
    r->a = ldexp(r->s, -r->level);
    size_t n = 0;
    for (size_t i = 0; i < r->nact; i++)
        for (int c = 0; c < 4; c++) {
            square q = {r->act[i].cell, (uint16_t)(2 * r->act[i].ox + (c & 1)),
                        (uint16_t)(2 * r->act[i].oy + (c >> 1))};
            if (!covered(r, q)) next[n++] = q;
        }
    free(r->act);
    r->act = next;
    r->nact = n;
}

/* One throw: a random point in a random active square.  Returns 1 when a
 * centre was placed. */
static int throw_one(rsa *r)
{
    size_t i = (size_t)gt_rng_below(&r->rng, r->nact);
    square q = r->act[i];
    double x0, y0;
    origin(r, q, &x0, &y0);
    double x = x0 + r->a * gt_rng_uniform(&r->rng);
    double y = y0 + r->a * gt_rng_uniform(&r->rng);
    r->throws++;
    /* x0 + a rounds to at most L; a point on the far edge is the near one */
    if (x >= r->L) x -= r->L;
    if (y >= r->L) y -= r->L;
    if (r->grid[2 * q.cell] < 0 && !overlaps(r, x, y, q.cell)) {
        r->xy[2 * r->placed] = r->grid[2 * q.cell] = x;
        r->xy[2 * r->placed + 1] = r->grid[2 * q.cell + 1] = y;
        r->placed++;
        r->act[i] = r->act[--r->nact]; /* its cell is now taken */
        return 1;
    }
    if (covered(r, q)) r->act[i] = r->act[--r->nact];
    return 0;
}

/* Place r->want centres, or stop at saturation.  Returns the count placed. */
static uint32_t rsa_run(rsa *r)
{
    while (r->placed < r->want && r->nact) {
        size_t tries = r->nact, hits = 0, t;
        for (t = 0; t < tries && r->nact && r->placed < r->want; t++) hits += (size_t)throw_one(r);
        if (r->placed == r->want || !r->nact) break;
        if ((double)hits >= ACCEPT_MIN * (double)t) continue;
        if (r->level < MAX_LEVEL) refine(r);
        else if (!hits) r->nact = 0; /* only remnants below a^2 each are left */
    }
    return r->placed;
}

static void rsa_init(rsa *r, double L, double dmin, uint32_t want, uint64_t seed)
{
    memset(r, 0, sizeof *r);
    r->L = L;
    r->d = dmin;
    r->d2 = dmin * dmin;
    double m = floor(L * sqrt(2.0) / dmin) + 1; /* so that s < dmin / sqrt(2) */
    if (m * m > MAX_CELLS)
        gt_die("a %g cm box with --dmin %g needs %.3g grid cells, more than the %u this program handles",
               L, dmin, m * m, MAX_CELLS);
    r->m = (uint32_t)m;
    r->s = L / m;
    size_t ncell = (size_t)r->m * r->m;
    r->grid = malloc(2 * ncell * sizeof *r->grid);
    r->xy = malloc((want ? 2 * (size_t)want : 1) * sizeof *r->xy);
    r->act = malloc(ncell * sizeof *r->act);
    if (!r->grid || !r->xy || !r->act) gt_die("out of memory (%zu grid cells)", ncell);
    for (size_t c = 0; c < ncell; c++) {
        r->grid[2 * c] = r->grid[2 * c + 1] = -1;
        r->act[c] = (square){(uint32_t)c, 0, 0};
    }
    r->nact = ncell;
    r->a = r->s;
    r->want = want;
    gt_rng_seed(&r->rng, seed);
}

static void rsa_free(rsa *r)
{
    free(r->grid);
    free(r->xy);
    free(r->act);
}

/* ---- main -------------------------------------------------------------- */

typedef struct {
    double L, diameter, dmin;
    uint32_t n;
    long seed;
    const char *output;
    int quiet;
} request;

static double coverage(double n, double d, double L) { return n * GT_PI * d * d / (4 * L * L); }

static void validate(const gt_opts *o, request *q)
{
    q->L = gt_num(o, "L", -INFINITY, INFINITY);
    q->diameter = gt_num(o, "diameter", -INFINITY, INFINITY);
    q->dmin = gt_num(o, "dmin", -INFINITY, INFINITY);
    q->seed = gt_int(o, "seed", 0, LONG_MAX);
    q->output = gt_str(o, "output");
    q->quiet = gt_flag(o, "quiet");
    if (!(q->L > 0)) gt_usage("option '--L': the box side must be positive, not %g", q->L);
    if (!(q->diameter > 0)) gt_usage("option '--diameter': must be positive, not %g", q->diameter);
    if (q->dmin < q->diameter)
        gt_usage("option '--dmin': %g is below the diameter %g: scatterers may not overlap", q->dmin,
                 q->diameter);
    if (!(q->dmin < q->L / 2))
        gt_usage("option '--dmin': %g is not below half the box side (%g)", q->dmin, q->L / 2);
    if (gt_given(o, "phi")) {
        if (gt_given(o, "n")) gt_usage("give --n or --phi, not both");
        double phi = gt_num(o, "phi", 0, INFINITY);
        double n = phi * 4 * q->L * q->L / (GT_PI * q->diameter * q->diameter);
        if (n > GF_MAX_SUBSTRATE)
            gt_usage("option '--phi': %g means %.3g scatterers, more than %u", phi, n, GF_MAX_SUBSTRATE);
        q->n = (uint32_t)lround(n);
    } else {
        q->n = (uint32_t)gt_int(o, "n", 0, GF_MAX_SUBSTRATE);
    }
    /* RSA cannot pass its jamming coverage: refuse at once rather than try */
    double cov = coverage(q->n, q->dmin, q->L);
    if (cov > RSA_JAMMING)
        gt_die("%u scatterers with dmin %g cm in a %g cm box mean coverage %.4f (n pi dmin^2 / 4 L^2), "
               "beyond the random sequential addition jamming limit %g (about %.0f fit)",
               q->n, q->dmin, q->L, cov, RSA_JAMMING,
               floor(RSA_JAMMING * 4 * q->L * q->L / (GT_PI * q->dmin * q->dmin)));
}

static gf_scene *make_scene(const request *q, int argc, char **argv)
{
    gf_scene *s = gf_scene_new();
    char buf[32];
    int rc = s ? GF_OK : GF_ENOMEM;
    if (!rc) rc = gf_scene_set_double(s, "L", q->L);
    snprintf(buf, sizeof buf, "%u", q->n);
    if (!rc) rc = gf_scene_set(s, "n-scatterers", buf);
    if (!rc) rc = gf_scene_set_double(s, "scatterer-diameter", q->diameter);
    if (!rc) rc = gf_scene_set_double(s, "dmin", q->dmin);
    snprintf(buf, sizeof buf, "%ld", q->seed);
    if (!rc) rc = gf_scene_set(s, "seed", buf);
    if (!rc) rc = gf_scene_set(s, "rng", GT_RNG_NAME);
    if (!rc) rc = gf_scene_set(s, "method", "random sequential addition over refined active squares");
    if (!rc) rc = gf_scene_add_history(s, "mksubstrate", GT_VERSION, argc, argv);
    if (rc) gt_die("out of memory");
    return s;
}

static void write_stream(gt_output *out, const gf_scene *scene, uint32_t n, const double *xy)
{
    gf_write_opts wo;
    gf_write_opts_default(&wo);
    gf_writer *w;
    int rc = gf_writer_open(&w, out->fd, gt_output_name(out), scene, &wo);
    if (!rc) {
        rc = gf_writer_put_substrate(w, n, xy);
        if (rc) gf_writer_abandon(w);
        else rc = gf_writer_close(w);
    }
    if (rc) gt_output_fail(out, rc);
    gt_output_commit(out);
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    signal(SIGPIPE, SIG_IGN); /* a closed output is an error code, not a signal */
    gt_opts o;
    gt_parse(&o, &tool, argc, argv);
    if (o.nargs) gt_usage("unexpected argument '%s'", o.args[0]);
    request q;
    validate(&o, &q);
    gt_output out;
    gt_output_open(&out, q.output, 1);

    double t0 = now();
    rsa r;
    rsa_init(&r, q.L, q.dmin, q.n, (uint64_t)q.seed);
    uint32_t placed = rsa_run(&r);
    if (placed < q.n)
        gt_die("saturated: placed %u of %u scatterers (coverage %.4f with dmin %g), no room is left "
               "(seed %ld; the jamming limit is about %g)",
               placed, q.n, coverage(placed, q.dmin, q.L), q.dmin, q.seed, RSA_JAMMING);
    double t1 = now();

    gf_scene *scene = make_scene(&q, argc, argv);
    write_stream(&out, scene, placed, r.xy);
    if (!q.quiet)
        gt_warn("%u scatterers, phi_hs %.4f, in %.3f s (%llu throws, refinement level %d)", placed,
                coverage(placed, q.diameter, q.L), t1 - t0, (unsigned long long)r.throws, r.level);
    gf_scene_free(scene);
    rsa_free(&r);
    gt_opts_free(&o);
    return GT_EXIT_OK;
}

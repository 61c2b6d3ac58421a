/* rdf -- the pair distribution function g(r) of horizontal distances.
 *
 * The grains of the quasi-2D gas live in a periodic L x L box; g(r) here is
 * the 2D one, of the distances between the (x, y) positions with the minimum
 * image, r in units of the grain diameter sigma, out to at most L/2
 * (doc/model.md, "Observables"; the paper's figures 9 to 11).  It is normalised
 * so that an uncorrelated (ideal) gas gives exactly 1 at every r:
 *
 *   g_k = C_k / (F N (N - 1) / L^2 * pi (r_{k+1}^2 - r_k^2))
 *
 * with C_k the ordered pairs (each pair counted twice) in [r_k, r_{k+1})
 * summed over the F frames.  For r <= L/2 the whole shell lies inside the
 * minimum-image square [-L/2, L/2]^2, so the exact annulus area is the right
 * measure; beyond L/2 it is not, and such an rmax is refused.
 *
 * Choices:
 *  - Only positions are inflated (gf_reader_want).  Positions are wrapped
 *    into [0, L) once per frame; every pair distance is then computed by one
 *    function, whatever the pair search, so the cell list and the all-pairs
 *    reference give identical counts (tests/rdf.c checks it).
 *  - Pair search: a cell list with cells at least rmax wide (O(N) per frame)
 *    when at least 4 x 4 cells fit; otherwise all N (N - 1) / 2 pairs, which
 *    at the default rmax = L/2 is no loss: about 79 % of all pairs are within
 *    rmax then and must be visited anyway.
 *  - Bins hold [r_k, r_{k+1}) with r_k = k w and w = rcut / nbins, the same
 *    edges numpy.histogram builds from range (0, rcut) and nbins, so
 *    MDAnalysis counts the very same pairs (tests/long/rdf_mdanalysis.sh).
 *  - Standard error: from the spread of g between blocks of consecutive
 *    frames, or between realisations with --ensemble.  The frame count of a
 *    stream read from a pipe is unknown in advance, so blocks start one frame
 *    long and pairs of blocks are merged whenever 2 B of them are full: at
 *    the end there are B to 2 B - 1 equal full blocks (plus a shorter last
 *    one, used in g but not in the error).  Memory is bounded, so
 *    `gransim ... | rdf` works for a run of any length.
 *
 * Known limits: the same N, L and sigma in every realisation; counts are
 * 64-bit, so overflow needs more than 1e19 pairs.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "gframe.h"
#include "gtool.h"


static const gt_param params[] = {
    {"output", GT_STR, "-", "", "output text file", 'o'},
    {"bin", GT_NUM, "0.02", "sigma", "bin width", 0},
    {"rmax", GT_NUM, NULL, "sigma", "largest r (default, and most: L/(2 sigma))", 0},
    {"L", GT_NUM, NULL, "cm", "box side, for a stream whose scene has no L", 0},
    {"sigma", GT_NUM, NULL, "cm", "grain diameter, for a stream whose scene has no sigma", 0},
    {"blocks", GT_INT, "10", "", "fewest blocks of consecutive frames for the standard error (2 to 1000)", 0},
    {"ensemble", GT_FLAG, NULL, "", "each argument (a file or a comma-joined file group) is one realisation", 0},
    GT_MIXED_PARAM,
    {"method", GT_STR, "auto", "", "pair search: cells, all (every pair) or auto", 0},
    GT_WINDOW_PARAMS,
    {"every", GT_INT, "1", "", "keep every k-th frame of the window", 0},
    {NULL}};

static const gt_tool tool = {
    "rdf", "[OPTION...] [FILE...]",
    "The 2D pair distribution function g(r) of horizontal distances (minimum image in the periodic "
    "L x L box), r in units of sigma, normalised so that an ideal gas gives 1 at every r.  Reads the "
    "files given, in order, as one trajectory (no file or '-' means standard input); with --ensemble "
    "each argument is one realisation.  Writes a text table: r, g, its standard error, pair counts.",
    params, 0};

enum { METHOD_AUTO, METHOD_CELLS, METHOD_ALL };
/* Bins after the last for the pairs beyond rcut, taken in turn: counting
 * them all in one would chain every increment to the one before. */
#define NOVERFLOW 4

/* The geometry and the bins, the same for every realisation. */
typedef struct {
    double L, sigma;  /* cm */
    double bw;        /* bin width, sigma */
    int nbins;
    double rcut;      /* nbins bins of width w = rcut / nbins, cm */
    double w, invw;
    double tol;       /* a float estimate of r / w within tol of an integer: exact_bin */
    double *edge;     /* nbins + 2 edges, cm: k w, then rcut, then infinity */
    int method;       /* METHOD_AUTO until the first frame, then METHOD_CELLS or METHOD_ALL */
    int nc_max;       /* most cells per side of side >= rcut */
    int nc;           /* cells per side of the cell list */
    uint32_t n;       /* grains, from the first frame (0 before) */
} geometry;

/* Counts of one realisation, in blocks of consecutive frames. */
typedef struct {
    int nblock_max;   /* 2 B */
    int nfull;        /* full blocks */
    long size;        /* frames per full block */
    long open_frames; /* frames in the open block, index nfull */
    uint64_t *count;  /* (2 B + 1) x (nbins + NOVERFLOW) unordered pair counts */
    uint64_t frames;
    uint32_t n;       /* grains */
} blocks;

/* Scratch space of the pair search. */
typedef struct {
    double *x, *y;     /* positions wrapped into [0, L) */
    double *cx, *cy;   /* the same sorted by cell */
    uint32_t *cell;    /* cell of each grain */
    uint32_t *start;   /* nc^2 + 1 offsets into cx, cy */
    double *r2;        /* squared distances of one grain's pairs */
    int32_t *kb;       /* and their estimated bins */
    uint32_t cap;
} scratch;

/* ---- the pair distance and its bin: one function for every search ----- */

/* Length of the minimum image of a difference d of two coordinates in
 * [0, L): min(|d|, L - |d|), the magnitude of d - L (d > L/2), d + L
 * (d < -L/2) or d, computed without a branch (a branch here would be
 * mispredicted for a good share of the pairs). */
static inline double min_image(double d, double L)
{
    double a = fabs(d), b = L - a;
    return a < b ? a : b;
}

/* The bin of distance sqrt(r2): the k with edge[k] <= r < edge[k + 1],
 * from r / w corrected against the edges themselves, so rounding in r / w
 * never moves a pair; r beyond rcut gives nbins (edge[nbins] = rcut,
 * edge[nbins + 1] = infinity). */
static inline int exact_bin(double r2, const geometry *g)
{
    double r = sqrt(r2), f = r * g->invw;
    int k = f < g->nbins ? (int)f : g->nbins;
    k -= r < g->edge[k];
    k += r >= g->edge[k + 1];
    return k;
}

/* Count the pairs of grain (xi, yi) with grains x[0..m-1], y[0..m-1] into
 * h (nbins bins, then NOVERFLOW bins for r >= rcut, never read).  The
 * estimated bins kb[] are final: a bin, an overflow bin or -1.
 *
 * Exact binning needs the double r = sqrt(r2), and a double square root is
 * the slowest step; so with SSE2 the bin is first estimated from a float
 * square root, four pairs at a time, and kept only when r / w is farther
 * than g->tol (several times the float error) from an integer; any other
 * pair (a few in 1e4) is binned by exact_bin.  Either way a pair lands in
 * the bin exact_bin gives it, so the counts are the same without SSE2, and
 * the same for every pair search, which all call this. */
static void count_pairs(double xi, double yi, const double *restrict x, const double *restrict y, uint32_t m,
                        const geometry *g, scratch *s, uint64_t *restrict h)
{
    const double L = g->L;
    double *restrict r2 = s->r2;
    int32_t *restrict kb = s->kb; /* the estimated bin, or -1: exact_bin */
    uint32_t j = 0;
#ifdef __SSE2__
    const __m128d vx = _mm_set1_pd(xi), vy = _mm_set1_pd(yi), vl = _mm_set1_pd(L), sign = _mm_set1_pd(-0.0);
    const __m128 invw = _mm_set1_ps((float)g->invw), fmax = _mm_set1_ps((float)g->nbins + 1.5f);
    const __m128 lo = _mm_set1_ps((float)g->tol), hi = _mm_set1_ps(1 - (float)g->tol);
    const __m128i last = _mm_set1_epi32(g->nbins - 1);
    const __m128i over = _mm_setr_epi32(g->nbins, g->nbins + 1, g->nbins + 2, g->nbins + 3);
    for (; j + 4 <= m; j += 4) {
        __m128d q[2];
        for (int h2 = 0; h2 < 2; h2++) {
            __m128d ax = _mm_andnot_pd(sign, _mm_sub_pd(_mm_loadu_pd(x + j + 2 * h2), vx));
            __m128d ay = _mm_andnot_pd(sign, _mm_sub_pd(_mm_loadu_pd(y + j + 2 * h2), vy));
            ax = _mm_min_pd(ax, _mm_sub_pd(vl, ax)); /* min(a, b) = a < b ? a : b, as min_image */
            ay = _mm_min_pd(ay, _mm_sub_pd(vl, ay));
            q[h2] = _mm_add_pd(_mm_mul_pd(ax, ax), _mm_mul_pd(ay, ay));
            _mm_storeu_pd(r2 + j + 2 * h2, q[h2]);
        }
        __m128 f = _mm_movelh_ps(_mm_cvtpd_ps(q[0]), _mm_cvtpd_ps(q[1]));
        f = _mm_min_ps(_mm_mul_ps(_mm_sqrt_ps(f), invw), fmax);
        __m128i k = _mm_cvttps_epi32(f);
        __m128 d = _mm_sub_ps(f, _mm_cvtepi32_ps(k)); /* exact: 0 <= d < 1 */
        __m128 near = _mm_or_ps(_mm_cmplt_ps(d, lo), _mm_cmpgt_ps(d, hi));
        __m128i beyond = _mm_cmpgt_epi32(k, last); /* k >= nbins: lane i to overflow bin nbins + i */
        k = _mm_or_si128(_mm_andnot_si128(beyond, k), _mm_and_si128(beyond, over));
        _mm_storeu_si128((__m128i *)(kb + j), _mm_or_si128(k, _mm_castps_si128(near)));
    }
#endif
    for (; j < m; j++) {
        double dx = min_image(x[j] - xi, L), dy = min_image(y[j] - yi, L);
        r2[j] = dx * dx + dy * dy;
        kb[j] = -1;
    }
    const int nbins = g->nbins;
    for (j = 0; j < m; j++) {
        int k = kb[j];
        if (k < 0) {
            k = exact_bin(r2[j], g);
            if (k >= nbins) k = nbins + (int)(j % NOVERFLOW);
        }
        h[k]++;
    }
}

/* Every pair i < j. */
static void pairs_all(scratch *s, uint32_t n, const geometry *g, uint64_t *h)
{
    for (uint32_t i = 0; i + 1 < n; i++)
        count_pairs(s->x[i], s->y[i], s->x + i + 1, s->y + i + 1, n - i - 1, g, s, h);
}

/* Pairs between cells a and b (a != b), or within a (a == b, i < j). */
static void pairs_cells(scratch *s, uint32_t a, uint32_t b, const geometry *g, uint64_t *h)
{
    for (uint32_t i = s->start[a]; i < s->start[a + 1]; i++) {
        uint32_t j0 = a == b ? i + 1 : s->start[b];
        if (j0 < s->start[b + 1])
            count_pairs(s->cx[i], s->cy[i], s->cx + j0, s->cy + j0, s->start[b + 1] - j0, g, s, h);
    }
}

/* Cell list: grains sorted by cell (counting sort), then each cell with
 * itself and its four forward neighbours (a half stencil, periodic), so with
 * nc >= 3 cells per side every pair of adjacent cells is visited once.
 * Cells are L / nc >= rcut wide: a pair closer than rcut is always in the
 * same or adjacent cells. */
static void pairs_celllist(scratch *s, uint32_t n, const geometry *g, uint64_t *h)
{
    const int nc = g->nc;
    const uint32_t ncell = (uint32_t)nc * (uint32_t)nc;
    const double scale = nc / g->L;
    memset(s->start, 0, (ncell + 1) * sizeof *s->start);
    for (uint32_t i = 0; i < n; i++) {
        int ix = (int)(s->x[i] * scale), iy = (int)(s->y[i] * scale);
        if (ix >= nc) ix = nc - 1;
        if (iy >= nc) iy = nc - 1;
        s->cell[i] = (uint32_t)iy * (uint32_t)nc + (uint32_t)ix;
        s->start[s->cell[i] + 1]++;
    }
    for (uint32_t c = 0; c < ncell; c++) s->start[c + 1] += s->start[c];
    /* place grains, advancing start[c]; then shift back */
    for (uint32_t i = 0; i < n; i++) {
        uint32_t p = s->start[s->cell[i]]++;
        s->cx[p] = s->x[i];
        s->cy[p] = s->y[i];
    }
    for (uint32_t c = ncell; c > 0; c--) s->start[c] = s->start[c - 1];
    s->start[0] = 0;
    static const int fwd[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (int cy = 0; cy < nc; cy++)
        for (int cx = 0; cx < nc; cx++) {
            uint32_t a = (uint32_t)cy * (uint32_t)nc + (uint32_t)cx;
            pairs_cells(s, a, a, g, h);
            for (int k = 0; k < 4; k++) {
                int bx = (cx + fwd[k][0] + nc) % nc, by = (cy + fwd[k][1] + nc) % nc;
                pairs_cells(s, a, (uint32_t)by * (uint32_t)nc + (uint32_t)bx, g, h);
            }
        }
}

/* ---- reading --------------------------------------------------------- */

static void *xcalloc(size_t n, size_t size)
{
    void *p = calloc(n ? n : 1, size);
    if (!p) gt_die("out of memory");
    return p;
}

static void scratch_fit(scratch *s, uint32_t n, const geometry *g)
{
    if (n <= s->cap) return;
    free(s->x), free(s->y), free(s->cx), free(s->cy), free(s->cell), free(s->r2), free(s->kb);
    s->x = xcalloc(n, sizeof *s->x);
    s->y = xcalloc(n, sizeof *s->y);
    s->r2 = xcalloc(n, sizeof *s->r2);
    s->kb = xcalloc(n, sizeof *s->kb);
    s->cx = xcalloc(n, sizeof *s->cx);
    s->cy = xcalloc(n, sizeof *s->cy);
    s->cell = xcalloc(n, sizeof *s->cell);
    if (!s->start && g->method == METHOD_CELLS)
        s->start = xcalloc((size_t)g->nc * (size_t)g->nc + 1, sizeof *s->start);
    s->cap = n;
}

static void scratch_free(scratch *s)
{
    free(s->x), free(s->y), free(s->cx), free(s->cy), free(s->cell), free(s->start), free(s->r2), free(s->kb);
}

/* Wrap x into [0, L); non-finite positions are a data error. */
static inline double wrap(double v, double L, const char *name, double t)
{
    double w = v - L * floor(v / L);
    if (w < 0) w += L;
    if (w >= L) w -= L;
    if (!(w >= 0 && w < L)) {
        if (!isfinite(v)) gt_die("%s: frame at t = %.17g: a position is not a finite number", name, t);
        w = 0; /* within rounding of L, i.e. of 0 */
    }
    return w;
}

/* Add the frame's pairs to the open block; close and merge blocks. */
static void add_frame(blocks *b, const gf_frame *f, const geometry *g, scratch *s, const char *name)
{
    const double *p = f->data[GF_POS];
    scratch_fit(s, f->n, g);
    for (uint32_t i = 0; i < f->n; i++) {
        s->x[i] = wrap(p[3 * i], g->L, name, f->time);
        s->y[i] = wrap(p[3 * i + 1], g->L, name, f->time);
    }
    const size_t nb = (size_t)g->nbins + NOVERFLOW; /* each block: the bins, then the overflow */
    uint64_t *h = b->count + (size_t)b->nfull * nb;
    if (g->method == METHOD_CELLS) pairs_celllist(s, f->n, g, h);
    else pairs_all(s, f->n, g, h);
    b->frames++;
    if (++b->open_frames < b->size) return;
    b->nfull++;
    b->open_frames = 0;
    if (b->nfull == b->nblock_max) {
        int half = b->nblock_max / 2;
        for (int i = 0; i < half; i++)
            for (size_t k = 0; k < nb; k++)
                b->count[i * nb + k] = b->count[2 * i * nb + k] + b->count[(2 * i + 1) * nb + k];
        b->nfull = half;
        b->size *= 2;
    }
    memset(b->count + (size_t)b->nfull * nb, 0, nb * sizeof *b->count);
}

/* L and sigma of a stream: the scene's, or the options' when the scene has
 * none; an option that contradicts the scene is refused. */
static double scene_value(const gf_scene *sc, const gt_opts *o, const char *key, const char *name)
{
    double v, opt = 0;
    int have_opt = gt_str(o, key) != NULL;
    if (have_opt) opt = gt_num(o, key, 1e-300, INFINITY);
    int rc = gf_scene_get_double(sc, key, &v);
    if (rc == GF_EFORMAT) gt_die("%s: scene key %s = '%s' is not a number", name, key, gf_scene_get(sc, key));
    if (rc == GF_END) {
        if (!have_opt) gt_die("%s: the scene has no %s: give it with --%s", name, key, key);
        return opt;
    }
    if (!(v > 0)) gt_die("%s: scene key %s = %.17g is not positive", name, key, v);
    if (have_opt && opt != v) gt_usage("--%s %.17g contradicts the stream's %s = %.17g (%s)", key, opt, key, v, name);
    return v;
}

/* Bins and pair search from L, sigma and the options. */
static void geometry_init(geometry *g, const gt_opts *o, double L, double sigma)
{
    g->L = L;
    g->sigma = sigma;
    g->bw = gt_num(o, "bin", 1e-9, 1e9);
    double half = L / (2 * sigma);
    double rmax = gt_str(o, "rmax") ? gt_num(o, "rmax", 1e-300, INFINITY) : half;
    if (rmax > half * (1 + 1e-12))
        gt_usage("--rmax %.17g is beyond L/(2 sigma) = %.17g: the shells would leave the minimum-image "
                 "domain of the box", rmax, half);
    double nb = floor(rmax / g->bw * (1 + 1e-12));
    if (nb < 1) gt_usage("--rmax %.17g is smaller than one bin (--bin %.17g)", rmax, g->bw);
    if (nb > 1e6) gt_usage("--rmax / --bin = %.3g bins: more than 1e6", nb);
    g->nbins = (int)nb;
    g->rcut = fmin(g->nbins * g->bw * sigma, L / 2);
    g->w = g->rcut / g->nbins;
    g->invw = 1 / g->w;
    /* the float estimate of r / w (at most nbins + 1.5 where it matters)
     * is within 4 float ulps, 2.4e-7 relative: keep it only farther than
     * 4 times that from an integer; with very many bins, never */
    g->tol = 1e-6 * (g->nbins + 2);
    if (g->tol > 0.25 || !(g->invw < 1e30)) g->tol = 1;
    g->edge = xcalloc((size_t)g->nbins + 2, sizeof *g->edge);
    for (int k = 0; k < g->nbins; k++) g->edge[k] = k * g->w;
    g->edge[g->nbins] = g->rcut;
    g->edge[g->nbins + 1] = INFINITY;
    /* cells of side L / nc >= rcut */
    double ncd = floor(L / g->rcut);
    g->nc_max = ncd > 1024 ? 1024 : (int)ncd; /* wider cells are still right */
    const char *m = gt_str(o, "method");
    if (!strcmp(m, "all")) g->method = METHOD_ALL;
    else if (!strcmp(m, "cells")) g->method = METHOD_CELLS;
    else if (!strcmp(m, "auto")) g->method = METHOD_AUTO;
    else gt_usage("--method: '%s' is not cells, all or auto", m);
    if (g->method == METHOD_CELLS && g->nc_max < 3)
        gt_usage("--method cells needs at least 3 cells of side >= rmax per box side: rmax <= L/3 = %.17g sigma",
                 L / (3 * sigma));
}

/* The pair search for n grains: cells of about CELL_GRAINS grains (fewer,
 * wider cells than rcut allows when the grains are few: a cell list of
 * nearly empty cells costs more than it saves), at least 3 per side when
 * asked for; auto takes the cell list from 4 x 4 cells on, where it visits
 * 9/16 of the pairs all pairs would. */
#define CELL_GRAINS 4
static void geometry_resolve(geometry *g, uint32_t n)
{
    int nc = (int)floor(sqrt((double)n / CELL_GRAINS));
    if (nc > g->nc_max) nc = g->nc_max;
    if (g->method == METHOD_CELLS && nc < 3) nc = 3;
    if (g->method == METHOD_AUTO) g->method = nc >= 4 ? METHOD_CELLS : METHOD_ALL;
    g->nc = nc;
    g->n = n;
}

static const char *group_name(const gt_group *gr)
{
    return gr->n == 1 && strcmp(gr->paths[0], "-") ? gr->paths[0] : gr->n == 1 ? "(stdin)" : gr->paths[0];
}

/* Read one realisation into b.  The first sets the geometry (have_geom 0),
 * the others must match it. */
static void read_realisation(const gt_group *gr, const gt_opts *o, geometry *g, int *have_geom, blocks *b,
                             scratch *s, gf_scene **scene, gt_ensemble *ens, int k)
{
    const char *name = group_name(gr);
    gf_reader *r = gt_open_inputs(gr->paths, gr->n);
    gf_reader_want(r, GF_FIELD_BIT(GF_POS));
    const gf_scene *sc = gf_reader_scene(r);
    gt_ensemble_add(ens, k, sc);
    if (!gf_scene_get(sc, "sigma") && !gt_str(o, "sigma")) gt_substrate_only(r, name);
    double L = scene_value(sc, o, "L", name), sigma = scene_value(sc, o, "sigma", name);
    if (!*have_geom) {
        geometry_init(g, o, L, sigma);
        *have_geom = 1;
        *scene = gf_scene_dup(sc);
        if (!*scene) gt_die("out of memory");
    } else if (L != g->L || sigma != g->sigma) {
        gt_die("%s: L = %.17g, sigma = %.17g differ from the first realisation's L = %.17g, sigma = %.17g", name, L,
               sigma, g->L, g->sigma);
    }
    long B = gt_int(o, "blocks", 2, 1000);
    memset(b, 0, sizeof *b);
    b->nblock_max = (int)(2 * B);
    b->size = 1;
    b->count = xcalloc((size_t)(2 * B + 1) * ((size_t)g->nbins + NOVERFLOW), sizeof *b->count);
    gt_window win;
    gt_window_init(&win, o);
    gf_frame f;
    int rc;
    while ((rc = gt_window_next(r, &win, &f)) == GF_OK) {
        gt_frame_use(r, &f, GF_FIELD_BIT(GF_POS)); /* present, finite, not absurd: never wrapped silently */
        if (b->frames == 0) {
            if (f.n < 2) gt_die("%s: %u grain%s: g(r) needs at least 2", name, f.n, f.n == 1 ? "" : "s");
            gt_box_check(name, sc, &f, 0); /* a scene L or sigma the positions contradict: warned of */
            b->n = f.n;
            if (!g->n) geometry_resolve(g, f.n);
            else if (f.n != g->n) gt_die("%s: %u grains, the first realisation has %u", name, f.n, g->n);
        }
        add_frame(b, &f, g, s, name);
    }
    if (rc != GF_END) gt_die_reader(r, rc);
    if (b->frames == 0) gt_substrate_only(r, name);
    gf_reader_close(r);
    if (b->frames == 0) gt_die("%s: no frame in the window", name);
}

/* ---- results --------------------------------------------------------- */

/* g of unordered counts c over `frames` frames of n grains. */
static void normalise(const geometry *g, const uint64_t *c, double frames, uint32_t n, double *out)
{
    double pairs = (double)n * (double)(n - 1) / (g->L * g->L); /* ordered pairs per area */
    for (int k = 0; k < g->nbins; k++) {
        double area = GT_PI * (g->edge[k + 1] * g->edge[k + 1] - g->edge[k] * g->edge[k]);
        out[k] = 2.0 * (double)c[k] / (frames * pairs * area);
    }
}

/* Accumulate the mean and the sum of squared deviations (Welford). */
static void welford(double *mean, double *m2, const double *x, int nbins, int count)
{
    for (int k = 0; k < nbins; k++) {
        double d = x[k] - mean[k];
        mean[k] += d / count;
        m2[k] += d * (x[k] - mean[k]);
    }
}

/* The first bin whose lower edge is at or beyond r = 1 sigma. */
static int contact_bin(const geometry *g)
{
    double k = ceil(1 / g->bw * (1 - 1e-12));
    return k < g->nbins ? (int)k : -1;
}

int main(int argc, char **argv)
{
    signal(SIGPIPE, SIG_IGN); /* a reader gone early is EPIPE, ended quietly by gt_close_stdout */
    gt_opts o;
    gt_parse(&o, &tool, argc, argv);
    int ensemble = gt_flag(&o, "ensemble");
    gt_int(&o, "blocks", 2, 1000);
    gt_int(&o, "every", 1, 1000000000);
    const char *m = gt_str(&o, "method");
    if (strcmp(m, "all") && strcmp(m, "cells") && strcmp(m, "auto"))
        gt_usage("--method: '%s' is not cells, all or auto", m);
    gt_window win;
    gt_window_init(&win, &o); /* checks --from and --to now */
    int ngroups;
    gt_group *groups = gt_groups(o.args, o.nargs, ensemble, &ngroups);
    if (ensemble && ngroups < 2)
        gt_usage("--ensemble needs at least 2 realisations for the error (got %d)", ngroups);
    if (gt_flag(&o, "mixed") && !ensemble) gt_usage("--mixed goes with --ensemble");
    gt_ensemble ens;
    gt_ensemble_init(&ens, groups, ngroups, gt_flag(&o, "mixed"));
    gt_ensemble_open(&ens); /* a mixed ensemble is refused before any frame is read or output opened */
    gt_output out;
    FILE *fp = gt_text_open(gt_str(&o, "output"), &out);

    geometry g = {0};
    int have_geom = 0;
    scratch s = {0};
    gf_scene *scene = NULL;
    double *gk = NULL, *mean = NULL, *m2 = NULL;
    uint64_t *total = NULL, frames = 0;
    uint32_t n = 0;
    int nsamples = 0;
    long block_size = 0;
    for (int r = 0; r < ngroups; r++) {
        blocks b;
        read_realisation(&groups[r], &o, &g, &have_geom, &b, &s, &scene, &ens, r);
        size_t nb = (size_t)g.nbins + NOVERFLOW; /* block stride: the bins, then the overflow */
        if (r == 0) {
            n = b.n;
            gk = xcalloc(nb, sizeof *gk);
            mean = xcalloc(nb, sizeof *mean);
            m2 = xcalloc(nb, sizeof *m2);
            total = xcalloc(nb, sizeof *total);
        }
        /* totals of this realisation: the full blocks and the open one */
        uint64_t *mine = b.count + (size_t)b.nfull * nb; /* open block: add the full ones into it */
        for (int i = 0; i < b.nfull; i++)
            for (size_t k = 0; k < nb; k++) mine[k] += b.count[i * nb + k];
        for (size_t k = 0; k < nb; k++) total[k] += mine[k];
        frames += b.frames;
        if (ensemble) {
            normalise(&g, mine, (double)b.frames, n, gk);
            welford(mean, m2, gk, g.nbins, ++nsamples);
        } else {
            if (b.nfull < 2)
                gt_die("%s: %llu frame%s in the window: the block error needs at least 2 (or use --ensemble)",
                       group_name(&groups[r]), (unsigned long long)b.frames, b.frames == 1 ? "" : "s");
            for (int i = 0; i < b.nfull; i++) {
                normalise(&g, b.count + (size_t)i * nb, (double)b.size, n, gk);
                welford(mean, m2, gk, g.nbins, ++nsamples);
            }
            block_size = b.size;
        }
        free(b.count);
    }
    scratch_free(&s);

    /* g: the ensemble mean of the realisations' g; for one trajectory, all
     * its frames. */
    if (ensemble) memcpy(gk, mean, (size_t)g.nbins * sizeof *gk);
    else normalise(&g, total, (double)frames, n, gk);
    double *se = xcalloc((size_t)g.nbins, sizeof *se);
    for (int k = 0; k < g.nbins; k++) se[k] = sqrt(m2[k] / ((double)nsamples * (nsamples - 1)));

    gt_ensemble_header(fp, argc, argv, &ens,
                    "r (sigma, bin centre), g, stderr of g, pairs (ordered pairs in the bin, all frames)");
    fprintf(fp, "# grains: %u\n# frames: %llu\n", n, (unsigned long long)frames);
    fprintf(fp, "# L: %.17g\n# sigma: %.17g\n", g.L, g.sigma);
    fprintf(fp, "# bin: %.17g\n# bins: %d\n# rmax: %.17g\n# rmax-cm: %.17g\n", g.bw, g.nbins, g.rcut / g.sigma,
            g.rcut);
    if (g.method == METHOD_CELLS) fprintf(fp, "# pairs-search: cell list, %d x %d cells\n", g.nc, g.nc);
    else fprintf(fp, "# pairs-search: all pairs\n");
    if (ensemble) fprintf(fp, "# error: spread of %d realisations\n", nsamples);
    else fprintf(fp, "# error: spread of %d blocks of %ld frames\n", nsamples, block_size);
    int kc = contact_bin(&g);
    if (kc >= 0)
        fprintf(fp, "# g-contact: %.17g %.17g\n# g-contact-bin: %.12g %.12g\n", gk[kc], se[kc],
                g.edge[kc] / g.sigma, g.edge[kc + 1] / g.sigma);
    else
        fprintf(fp, "# g-contact: nan nan\n# g-contact-bin: none (rmax below 1 sigma)\n");
    fprintf(fp, "# realisations: %d\n", ngroups);
    for (int k = 0; k < g.nbins && !ferror(fp); k++)
        fprintf(fp, "%.17g %.17g %.17g %llu\n", 0.5 * (g.edge[k] + g.edge[k + 1]) / g.sigma, gk[k], se[k],
                2ULL * (unsigned long long)total[k]);
    gt_text_close(fp, &out);

    free(gk), free(mean), free(m2), free(total), free(se), free(g.edge);
    gf_scene_free(scene);
    gt_ensemble_free(&ens);
    gt_groups_free(groups, ngroups);
    gt_opts_free(&o);
    return 0;
}

/* gt_check.c -- do the data and the scene agree?
 *
 * The tools trust the scene for the box (L), the grain size (sigma) and how
 * frames are named; a scene typed by hand or packed from another code can
 * be wrong in ways that still give numbers: L = 4 for a box of 40 gives a
 * packing fraction of 19.6 and a g(r), wrapped positions give a D five
 * times too large.  These checks catch what the data themselves contradict:
 *  - gt_scene_check_values: every value a scene is given where the suite
 *    knows what it must be (a number, positive, a restitution in (0, 1]),
 *    and a packing fraction a plane can hold (pi / sqrt(12) = 0.9069 for
 *    discs of diameter sigma);
 *  - gt_box_check: the positions of a first frame spread over no more than
 *    a few box sides (unwrapped positions leave the box as grains diffuse,
 *    but a frame spans the box plus twice the farthest excursion, a few L
 *    in a long transient at most; a box side ten times too small shows);
 *  - gt_unwrap: positions that stay inside the box while a grain jumps by
 *    more than L/2 between frames are wrapped: refused, naming the first
 *    grain and frame that jump, or unwrapped by the minimum image when asked
 *    (right while no grain moves L/2 between frames), or, in msd, which
 *    reads streams packed before this check, warned of.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gtool.h"

#define MAX_PHI 0.9069 /* pi / sqrt(12): discs in hexagonal packing */
/* unwrapped positions of one frame spread over the box and twice the
 * farthest any grain has gone since the start: a few L at most */
#define SPREAD 4.0

/* What the suite knows a scene value must be. */
enum { POSITIVE, NONNEG, RESTITUTION, COUNT };
static const struct {
    const char *key;
    int kind;
} known[] = {
    {"L", POSITIVE}, {"sigma", POSITIVE}, {"density", POSITIVE}, {"gap", POSITIVE}, {"freq", POSITIVE},
    {"tn", POSITIVE}, {"dt", POSITIVE}, {"every", POSITIVE}, {"gravity", NONNEG}, {"time", NONNEG},
    {"transient", NONNEG}, {"amplitude", NONNEG}, {"gamma", NONNEG}, {"phi", NONNEG},
    {"scatterer-diameter", POSITIVE}, {"mu-sphere", NONNEG}, {"mu-scatterer", NONNEG}, {"mu-floor", NONNEG},
    {"mu-ceiling", NONNEG}, {"en", RESTITUTION}, {"en-scatterer", RESTITUTION}, {"en-plate", RESTITUTION},
    {"n", COUNT}, {"n-scatterers", COUNT}, {"every-steps", COUNT}, {"seed", COUNT},
};

void gt_scene_check_values(const gf_scene *s, const char *name)
{
    for (size_t i = 0; i < sizeof known / sizeof *known; i++) {
        const char *v = gf_scene_get(s, known[i].key);
        if (!v) continue;
        double x;
        if (gf_scene_get_double(s, known[i].key, &x) != GF_OK)
            gt_die("%s: scene key %s = '%s' is not a number", name, known[i].key, v);
        int bad = 0;
        const char *want = "";
        switch (known[i].kind) {
        case POSITIVE: bad = !(x > 0), want = "a positive number"; break;
        case NONNEG: bad = !(x >= 0), want = "a number >= 0"; break;
        case RESTITUTION: bad = !(x > 0 && x <= 1), want = "a restitution in (0, 1]"; break;
        default: bad = !(x >= 0) || x != floor(x), want = "a whole number >= 0"; break;
        }
        if (bad) gt_die("%s: scene key %s = %s: must be %s", name, known[i].key, v, want);
    }
}

/* n grains of diameter sigma in a box of side L. */
static void check_packing(const char *name, double L, double sigma, uint32_t n, int fatal)
{
    double phi = (double)n * GT_PI * sigma * sigma / (4 * L * L);
    if (phi <= MAX_PHI) return;
    const char *fmt = "%s: %u grains of sigma = %g cm in a box of L = %g cm give a packing fraction of %.3g, more than "
                      "a plane holds (%.4f): is L or sigma wrong?";
    if (fatal) gt_die(fmt, name, n, sigma, L, phi, MAX_PHI);
    gt_warn(fmt, name, n, sigma, L, phi, MAX_PHI);
}

int gt_box_check(const char *name, const gf_scene *s, const gf_frame *f, int fatal)
{
    double L, sigma;
    if (gf_scene_get_double(s, "L", &L) != GF_OK || !(L > 0) || !isfinite(L)) return 0;
    if (gf_scene_get_double(s, "sigma", &sigma) == GF_OK && sigma > 0 && isfinite(sigma))
        check_packing(name, L, sigma, f->n, fatal);
    if (!(f->fields & GF_FIELD_BIT(GF_POS))) return 0;
    const double *p = f->data[GF_POS];
    for (int c = 0; c < 2 && f->n; c++) {
        double lo = p[c], hi = p[c];
        uint32_t ilo = 0, ihi = 0;
        for (uint32_t i = 1; i < f->n; i++) {
            double x = p[3 * i + c];
            if (x < lo) lo = x, ilo = i;
            if (x > hi) hi = x, ihi = i;
        }
        if (hi - lo <= SPREAD * L) continue;
        const char *fmt = "%s: the grains of the frame at t = %.9g s spread over %.9g cm in %c (grain %u at %.9g, "
                          "grain %u at %.9g), more than %g times the scene's box side L = %g cm: is L right?";
        if (fatal) gt_die(fmt, name, f->time, hi - lo, "xy"[c], ilo, lo, ihi, hi, SPREAD, L);
        gt_warn(fmt, name, f->time, hi - lo, "xy"[c], ilo, lo, ihi, hi, SPREAD, L);
        return -1;
    }
    return 0;
}

void gt_unwrap_init(gt_unwrap *u, double L, int mode)
{
    memset(u, 0, sizeof *u);
    u->L = L;
    u->unwrap = mode;
    u->inside = 1;
}

void gt_unwrap_free(gt_unwrap *u)
{
    free(u->prev);
    free(u->raw);
    u->prev = u->raw = NULL;
}

void gt_unwrap_frame(gt_unwrap *u, const char *name, gf_frame *f, long frame)
{
    if (!(u->L > 0) || !(f->fields & GF_FIELD_BIT(GF_POS))) return;
    double L = u->L, *p = f->data[GF_POS];
    size_t n = f->n;
    if (!u->prev) {
        u->prev = malloc(2 * n * sizeof *u->prev + 1);
        u->raw = malloc(2 * n * sizeof *u->raw + 1);
        if (!u->prev || !u->raw) gt_die("out of memory");
        u->n = n;
    }
    /* inside the box, [0, L] or a box centred on 0, with a rounding's slack */
    double lo = -L * (0.5 + 1e-9), hi = L * (1 + 1e-9);
    for (size_t i = 0; i < n && u->inside; i++)
        for (int c = 0; c < 2; c++) u->inside &= p[3 * i + c] >= lo && p[3 * i + c] <= hi;
    if (u->frames > 0) {
        for (size_t i = 0; i < n; i++)
            for (int c = 0; c < 2; c++) {
                double x = p[3 * i + c], d = x - u->raw[2 * i + c];
                if (u->unwrap == GT_WRAP_UNWRAP) {
                    /* the minimum image of the step from the last raw position */
                    d -= L * nearbyint(d / L);
                    p[3 * i + c] = u->prev[2 * i + c] + d;
                } else if (fabs(d) > L / 2 && u->inside && u->unwrap == GT_WRAP_WARN) {
                    if (!u->warned)
                        gt_warn("warning: %s: grain %zu jumps by %.6g cm in %c between t = %.9g s and %.9g s, about "
                                "the box side L = %g, while every position stays in the box: the positions look "
                                "wrapped, and %s needs unwrapped ones (gframe pack --unwrap makes them)",
                                name, i, d, "xy"[c], u->prev_t, f->time, L, gt_prog());
                    u->warned = 1;
                } else if (fabs(d) > L / 2 && u->inside) {
                    gt_die("%s: wrapped positions: grain %zu jumps by %.6g cm in %c between t = %.9g s and %.9g s "
                           "(frames %ld and %ld), about the box side L = %g, while every position stays in the box: "
                           "give unwrapped positions (LAMMPS: dump xu yu zu, or x y z with ix iy iz), or --unwrap to "
                           "unwrap them by the minimum image (right while no grain moves L/2 between frames)",
                           name, i, d, "xy"[c], u->prev_t, f->time, frame - 1, frame, L);
                }
                u->raw[2 * i + c] = x;
            }
    } else {
        for (size_t i = 0; i < n; i++)
            for (int c = 0; c < 2; c++) u->raw[2 * i + c] = p[3 * i + c];
    }
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 2; c++) u->prev[2 * i + c] = p[3 * i + c];
    u->prev_t = f->time;
    u->frames++;
}

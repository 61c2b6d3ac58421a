/* gs_freeflight.c -- certificates of free flight: for each grain, a step up
 * to which it provably touches nothing, so its contact search can be skipped.
 *
 * A grain without contact moves under gravity alone: z(t) = z + vz t -
 * g t^2/2, x and y linear.  Two such grains approach each other at a constant
 * relative velocity (gravity cancels).  The plates move at most A w in speed.
 * So, from the state after a step, the first contact with
 *   the floor cannot come before  gap_f = z - z_f - R  is used up by a fall of
 *     max(0, -vz) t + g t^2/2 plus a floor rising at A w;
 *   the ceiling:  gap_c = z_f + h - z - R, closed at max(0, vz) + A w;
 *   a scatterer:  either the grain's height above the floor must fall below
 *     rc (as for the floor), or its horizontal distance to that scatterer
 *     must shrink to rc at the horizontal speed |v_xy|;
 *   a grain j:    d_ij - sigma closed at |v_i - v_j|.
 * Candidates come from the Verlet lists, which bound everyone else; a list
 * rebuild clears every certificate.  A certificate that counted on a
 * neighbour's free flight is withdrawn as soon as that neighbour is touched.
 * The motion itself is still integrated every step for every grain, so a run
 * with skipping is bit for bit the run without it: only searches that could
 * not find anything are left out.
 */
#include <math.h>

#include "gs_sim.h"
#include "gs_step.h"

/* Slack taken off every gap: positions are integrated, not exact; keep far
 * from equality. */
static double slack(const gs_model *m) { return 1e-9 * m->sigma; }

/* Time for a gap to close against a fall of b t + g t^2 / 2 (g >= 0). */
static double fall_time(double gap, double b, double g)
{
    if (gap <= 0) return 0;
    if (g > 0) {
        /* the positive root of g t^2/2 + b t = gap, without cancellation */
        double q = sqrt(b * b + 2 * g * gap);
        return b >= 0 ? 2 * gap / (b + q) : (q - b) / g;
    }
    return b > 0 ? gap / b : INFINITY;
}

/* Two bounds on how fast a gap to the floor (or to something on it) can
 * close, each valid alone, so the later time of the two holds:
 *  - lab frame: the grain falls by its speed and g tau^2/2, the floor rises
 *    by at most A w tau;
 *  - floor frame: the floor's height is A sin(w t), whose second derivative
 *    is at most A w^2, so it moves by v_f tau plus at most A w^2 tau^2/2:
 *    the gap closes at the grain's speed relative to the floor, u = v - v_f,
 *    plus G tau^2/2 with G = g + A w^2.  Much the better for grains moving
 *    with the floor (resting, hopping, carried on the scatterers). */
static double floor_gap_time(double gap, double closing_lab, double g, double closing_floor, double G)
{
    return gs_hi(fall_time(gap, closing_lab, g), fall_time(gap, closing_floor, G));
}
/* min(t, floor_gap_time(...)), the same value, without the second bound
 * when the first already reaches t (most calls: roots and divisions are the
 * certificates' cost) */
static double floor_gap_time_below(double t, double gap, double closing_lab, double g, double closing_floor,
                                   double G)
{
    double lab = fall_time(gap, closing_lab, g);
    if (lab >= t) return t;
    return gs_lo(t, gs_hi(lab, fall_time(gap, closing_floor, G)));
}

double gs_wall_free_time(const gs_sim *s, uint32_t i, double zf, double vzf)
{
    const gs_model *m = &s->m;
    const double *x = s->s.b[i].pos, *v = s->s.b[i].vel;
    double aw = m->amplitude * m->w, aw2 = aw * m->w, g = m->gravity, G = g + aw2;
    double eps = slack(m);
    double h = x[2] - zf, uz = v[2] - vzf; /* height and vertical speed relative to the floor */
    double down = gs_hi(0, -v[2]) + aw, up = gs_hi(0, v[2]) + aw;
    /* the ceiling: closing at u_z, the ceiling's own lag at most (A w^2 - g)
     * tau^2/2 ahead of the grain's fall when the drive beats gravity */
    double tc = m->gap - h - m->radius - eps;
    double t = tc <= 0 ? 0 : gs_hi(up > 0 ? tc / up : INFINITY, fall_time(tc, uz, gs_hi(0, aw2 - g)));
    t = floor_gap_time_below(t, h - m->radius - eps, down, g, -uz, G);
    if (s->s.nsub) {
        double tv = floor_gap_time_below(t, h - m->rc_scat - eps, down, g, -uz, G);
        if (tv < t) {
            /* Scatterer k, on the floor plane, is at r0 = x - X_k now.  The
             * grain moves by v tau - g tau^2/2 z and the floor by at most
             * A w tau, so |r(tau)| >= |r0 + v tau| - g tau^2/2 - A w tau >=
             * r0 + (r0/|r0| . v) tau - g tau^2/2 - A w tau (Cauchy-Schwarz):
             * a gap closed at A w - r^.v plus the fall, which a grain moving
             * away closes slowly or never; or, in the floor's frame, at
             * -r^.u plus G tau^2/2 (floor_gap_time).  Horizontally,
             * |d(tau)| >= d0 + (d^.v) tau.  Contact needs both gaps closed:
             * the later of the two, for the earliest scatterer. */
            double vh = sqrt(v[0] * v[0] + v[1] * v[1]);
            double vr = sqrt(vh * vh + v[2] * v[2]) + aw, ur = sqrt(vh * vh + uz * uz), th = INFINITY;
            const gs_scat_entry *list = s->scat + (size_t)i * s->scat_cap;
            /* Every scatterer not listed is at least rc + skin_scat/2 away
             * (the list holds those within rc + skin_scat of sref, and the
             * grain is within skin_scat/2 of sref): bounded as one at that
             * distance approached head-on, a bound that does not depend on
             * when the list was made. */
            double dc = m->rc_scat + 0.5 * s->skin_scat;
            double gh = dc - m->rc_scat - eps, g3 = sqrt(dc * dc + h * h) - m->rc_scat - eps;
            th = gs_hi(vh > 0 ? gh / vh : INFINITY, floor_gap_time(g3, vr, g, ur, G));
            double rc = m->rc_scat;
            for (uint32_t q = 0; q < s->g[i].scat_count; q++) {
                double dx = x[0] - list[q].x, dy = x[1] - list[q].y, dh2 = dx * dx + dy * dy;
                /* horizontally farther than rc + vh th: cannot beat th */
                double reach = rc + vh * th;
                if (dh2 >= reach * reach) continue;
                double dh = sqrt(dh2), r3 = sqrt(dh2 + h * h);
                double gq = dh - m->rc_scat - eps, g3q = r3 - m->rc_scat - eps;
                double closing_h = -(dx * v[0] + dy * v[1]) / dh;
                double tq = gq <= 0 ? 0 : (closing_h > 0 ? gq / closing_h : INFINITY);
                if (tq >= th) continue;
                double rv = (dx * v[0] + dy * v[1]) / r3;
                /* th = min(th, max(tq, the fall's bound)) */
                th = gs_hi(tq, floor_gap_time_below(th, g3q, aw - rv - h * v[2] / r3, g, -rv - h * uz / r3, G));
            }
            t = gs_lo(t, gs_hi(tv, th));
        }
    }
    return t;
}

/* Neighbour entry e of a grain at x: the separation d = x - xj less the
 * image offset of the lists, and its length. */
static double pair_sep(const gs_pair_entry *e, const double *x, const double *xj, double d[3])
{
    d[0] = x[0] - xj[0] - e->ox;
    d[1] = x[1] - xj[1] - e->oy;
    d[2] = x[2] - xj[2];
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

/* Two grains in free flight move apart linearly (gravity cancels):
 * |d + dv tau| >= |d| + (d^.dv) tau, a gap closed at -d^.dv or never. */
static double free_pair_time(double gap, const double d[3], double r, const double *v, const double *vj)
{
    double closing = -(d[0] * (v[0] - vj[0]) + d[1] * (v[1] - vj[1]) + d[2] * (v[2] - vj[2])) / r;
    return gap <= 0 ? 0 : (closing > 0 ? gap / closing : INFINITY);
}

double gs_free_time(const gs_sim *s, uint32_t i, double zf, double vzf)
{
    const double *x = s->s.b[i].pos, *v = s->s.b[i].vel;
    double t = gs_wall_free_time(s, i, zf, vzf);
    const gs_pair_entry *list = s->nb + (size_t)i * s->nb_cap;
    for (uint32_t q = 0; q < s->g[i].nb_count && t > 0; q++) {
        uint32_t j = list[q].j;
        double xj[3], vj[3], d[3];
        gs_current(s, j, xj, vj);
        double r = pair_sep(&list[q], x, xj, d);
        t = gs_lo(t, free_pair_time(r - s->m.sigma - slack(&s->m), d, r, v, vj));
    }
    return t;
}

/* A neighbour that only meets plates and scatterers cannot speed up much.
 * In the floor's frame (velocity u = v - v_floor z) its energy E = m u^2/2 +
 * I w^2/2 + the elastic energy of its contacts only decreases, but for the
 * work of gravity and of the frame's acceleration, at most m G |u| with G =
 * g + A w^2: so d sqrt(2E/m)/dt <= G, and |v(t + tau)| <= S0 + A w + G tau
 * with S0 = sqrt(2E/m) now.  A grain in free flight has |v(t + tau)| <= |v| +
 * g tau.  So the gap closes by at most (S0 + A w + |v_i|) tau + (G + g)
 * tau^2/2, whatever the neighbour's plate and scatterer contacts do; only a
 * grain-grain contact, or a plate contact under the centre law of plate
 * friction (which spins a grain up and can add energy), breaks this: either
 * marks the grain unbounded and wakes its neighbours.  S0 gets
 * 5% of margin for the integrator's energy error (of order (dt/t_n)^2). */
static double energy_free_time(const gs_sim *s, double gap, double speed_i, uint32_t j, const double *vj, double vzf)
{
    const gs_model *m = &s->m;
    const double *wj = s->s.w[j].omega;
    double uz = vj[2] - vzf;
    double e2 = vj[0] * vj[0] + vj[1] * vj[1] + uz * uz +
                m->inertia / m->mass * (wj[0] * wj[0] + wj[1] * wj[1] + wj[2] * wj[2]);
    if (s->g[j].touched) e2 += 2 * s->eel[j] / m->mass;
    double aw = m->amplitude * m->w, G = m->gravity + m->amplitude * m->w * m->w;
    return fall_time(gap, 1.05 * sqrt(e2) + aw + speed_i, G + m->gravity);
}

/* The energy bound is taken when it promises at least this fraction of the
 * exact one: it then survives the neighbours' plate and scatterer contacts,
 * which wake grains that rely on the exact one (0.25 did the least work on
 * the paper's scene: make bench). */
#define GS_ENERGY_BOUND_MIN 0.25

double gs_jump_free_time(const gs_sim *s, uint32_t i, double tw, double vzf, int *relies)
{
    const double *x = s->s.b[i].pos, *v = s->s.b[i].vel;
    double tx = tw, te = tw;
    double speed_i = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const gs_pair_entry *list = s->nb + (size_t)i * s->nb_cap;
    for (uint32_t q = 0; q < s->g[i].nb_count && te > 0; q++) {
        uint32_t j = list[q].j;
        if (s->g[j].unbounded) return *relies = 0, 0.0;
        double xj[3], vj[3], d[3];
        gs_current(s, j, xj, vj);
        double r = pair_sep(&list[q], x, xj, d), gap = r - s->m.sigma - slack(&s->m);
        if (gap <= 0) return *relies = 0, 0.0;
        double t_e = energy_free_time(s, gap, speed_i, j, vj, vzf);
        te = gs_lo(te, t_e);
        /* a touched neighbour changes course: only the energy bound holds */
        tx = gs_lo(tx, s->g[j].touched ? t_e : free_pair_time(gap, d, r, v, vj));
    }
    /* the exact bound holds only while the free neighbours stay free: the
     * certificate then relies on them (a plate or scatterer contact of one
     * wakes this grain); the energy bound does not */
    if (te >= GS_ENERGY_BOUND_MIN * tx) return *relies = 0, te;
    return *relies = 1, tx;
}

void gs_freeflight_update(gs_sim *s)
{
    uint32_t n = s->s.n;
    uint64_t step = s->s.step;
    uint64_t *ns = s->next_search;
    double dt = s->m.dt, zf, vzf;
    gs_drive(s, step, &zf, &vzf);
    /* Touched grains change course: they and their neighbours (whose
     * certificates assumed their free flight) are searched next step. */
    for (uint32_t t = 0; t < s->ntouched; t++) {
        uint32_t i = s->tlist[t];
        ns[i] = 0;
        const gs_pair_entry *list = s->nb + (size_t)i * s->nb_cap;
        for (uint32_t q = 0; q < s->g[i].nb_count; q++)
            if (ns[list[q].j] > step + 1) ns[list[q].j] = step + 1;
    }
    /* Grains searched this step and found free get a new certificate: the
     * steps step+1 .. step+k are contact-free, with one step of margin. */
    for (uint32_t i = 0; i < n; i++) {
        if (ns[i] > step || s->g[i].touched) continue;
        double t = gs_free_time(s, i, zf, vzf);
        double k = gs_floor(t / dt) - 1;
        if (k < 1) continue;
        if (k > 1e9) k = 1e9;
        ns[i] = step + (uint64_t)k + 1;
    }
}

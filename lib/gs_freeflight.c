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

/* Time for a gap to close against a fall of b t + g t^2 / 2 (g >= 0). */
static double fall_time(double gap, double b, double g)
{
    if (gap <= 0) return 0;
    if (g > 0) return 2 * gap / (b + sqrt(b * b + 2 * g * gap)); /* the positive root, stably */
    return b > 0 ? gap / b : INFINITY;
}

static double grain_free_time(const gs_sim *s, uint32_t i, double zf)
{
    const gs_model *m = &s->m;
    const double *x = &s->s.pos[3 * i], *v = &s->s.vel[3 * i];
    double aw = m->amplitude * m->w, g = m->gravity;
    /* slack: positions are integrated, not exact; keep far from equality */
    double eps = 1e-9 * m->sigma;
    double h = x[2] - zf;
    double down = fmax(0, -v[2]) + aw, up = fmax(0, v[2]) + aw;
    double t = fall_time(h - m->radius - eps, down, g);
    double tc = m->gap - h - m->radius - eps;
    t = fmin(t, tc <= 0 ? 0 : (up > 0 ? tc / up : INFINITY));
    if (s->s.nsub) {
        double tv = fall_time(h - m->rc_scat - eps, down, g);
        if (tv < t) {
            /* per scatterer, the best of: the horizontal gap closed at |v_xy|,
             * and the 3D gap closed at |v - v_floor| plus the fall */
            double vh = sqrt(v[0] * v[0] + v[1] * v[1]);
            double vr = sqrt(vh * vh + v[2] * v[2]) + aw, th = INFINITY;
            const gs_scat_entry *list = s->scat + (size_t)i * s->scat_cap;
            for (uint32_t q = 0; q < s->scat_count[i] && th > tv; q++) {
                double dx = x[0] - list[q].x, dy = x[1] - list[q].y, dh2 = dx * dx + dy * dy;
                double gh = sqrt(dh2) - m->rc_scat - eps, g3 = sqrt(dh2 + h * h) - m->rc_scat - eps;
                double tq = gh <= 0 ? 0 : (vh > 0 ? gh / vh : INFINITY);
                tq = fmax(tq, fall_time(g3, vr, g));
                if (tq < th) th = tq;
            }
            t = fmin(t, fmax(tv, th));
        }
    }
    const double *pos = s->s.pos, *vel = s->s.vel;
    for (uint32_t q = s->nbr_start[i]; q < s->nbr_start[i + 1] && t > 0; q++) {
        uint32_t j = s->nbr[q];
        double d[3] = {x[0] - pos[3 * j], x[1] - pos[3 * j + 1], x[2] - pos[3 * j + 2]};
        d[0] -= m->L * nearbyint(d[0] / m->L);
        d[1] -= m->L * nearbyint(d[1] / m->L);
        double dv[3] = {v[0] - vel[3 * j], v[1] - vel[3 * j + 1], v[2] - vel[3 * j + 2]};
        double gap = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - m->sigma - eps;
        double speed = sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
        double tq = gap <= 0 ? 0 : (speed > 0 ? gap / speed : INFINITY);
        if (tq < t) t = tq;
    }
    return t;
}

void gs_freeflight_update(gs_sim *s)
{
    uint32_t n = s->s.n;
    uint64_t step = s->s.step;
    uint64_t *ns = s->next_search;
    double dt = s->m.dt, zf = gs_floor_z(&s->m, (double)step * dt);
    /* Touched grains change course: they and their neighbours (whose
     * certificates assumed their free flight) are searched next step. */
    for (uint32_t t = 0; t < s->ntouched; t++) {
        uint32_t i = s->tlist[t];
        ns[i] = 0;
        for (uint32_t q = s->nbr_start[i]; q < s->nbr_start[i + 1]; q++)
            if (ns[s->nbr[q]] > step + 1) ns[s->nbr[q]] = step + 1;
    }
    /* Grains searched this step and found free get a new certificate: the
     * steps step+1 .. step+k are contact-free, with one step of margin. */
    for (uint32_t i = 0; i < n; i++) {
        if (ns[i] > step || s->touched[i]) continue;
        double t = grain_free_time(s, i, zf);
        double k = floor(t / dt) - 1;
        if (k < 1) continue;
        if (k > 1e9) k = 1e9;
        ns[i] = step + (uint64_t)k + 1;
    }
}

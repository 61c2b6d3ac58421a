/* gs_step.h -- the parts of the step that the integrators share (gs_sim.c
 * defines them; gs_jump.c and gs_freeflight.c use them).  Internal to the
 * simulator: not installed. */
#ifndef GS_STEP_H
#define GS_STEP_H

#include <math.h>

#include "gs_sim.h"

/* Contacts of grain i with the plates and its listed scatterers, at floor
 * height zf and floor speed vzf; forces and torques added, contacts noted. */
void gs_walls(gs_sim *s, uint32_t i, double zf, double vzf);
/* The contact of the pair (i, e->j), if any. */
void gs_pair(gs_sim *s, uint32_t i, const gs_pair_entry *e);
/* Move grain i and predict its velocity and spin (doc/model.md "Integration"),
 * with the same arithmetic as the step over every grain. */
static inline void gs_predict_one(gs_sim *s, uint32_t i)
{
    double dt = s->m.dt, hdt2 = 0.5 * dt * dt;
    gs_body *b = &s->s.b[i];
    double *x = b->pos, *vs = s->wk[i].vstar;
    const double *v = b->vel, *a = b->acc;
    for (int c = 0; c < 3; c++) {
        x[c] += v[c] * dt + a[c] * hdt2;
        vs[c] = v[c] + a[c] * dt;
    }
    if (s->m.any_friction) {
        double *ws = s->wk[i].wstar;
        const double *w = s->s.w[i].omega, *al = s->s.w[i].alpha;
        for (int c = 0; c < 3; c++) ws[c] = w[c] + al[c] * dt;
    }
}
/* Correct grain i (doc/model.md "Integration"): v += (a + a_new) dt/2 and
 * a = a_new for x and y, for z too when with_z (a_new_z = F_z/m - g), and
 * for the spin when there is friction.  The plain step corrects z of every
 * grain in a loop of its own; the arithmetic is the same. */
static inline void gs_correct_one(gs_sim *s, uint32_t i, double hdt, double im, double iI, double g, int with_z)
{
    gs_body *b = &s->s.b[i];
    const double *f = s->wk[i].force;
    double *v = b->vel, *a = b->acc;
    for (int c = 0; c < 2; c++) {
        double an = f[c] * im;
        v[c] += (a[c] + an) * hdt;
        a[c] = an;
    }
    if (with_z) {
        double an = f[2] * im - g;
        v[2] += (a[2] + an) * hdt;
        a[2] = an;
    }
    if (s->m.any_friction) {
        double *w = s->s.w[i].omega, *al = s->s.w[i].alpha;
        const double *tq = s->wk[i].torque;
        for (int c = 0; c < 3; c++) {
            double aln = tq[c] * iI;
            w[c] += (al[c] + aln) * hdt;
            al[c] = aln;
        }
    }
}
/* Grain i's accelerations and spin are finite: a NaN or an infinity
 * anywhere makes their sum non-finite (finite values this large, 1e308,
 * would be as wrong). */
static inline int gs_grain_finite(const gs_sim *s, uint32_t i)
{
    const double *a = s->s.b[i].acc, *w = s->s.w[i].omega;
    return isfinite(a[0] + a[1] + a[2] + w[0] + w[1] + w[2]);
}
/* The floor's height and speed at step `step` (gs_drive.c), a function of
 * the step alone; gs_drive_init fills its table (allocated by gs_sim_init)
 * from the model. */
void gs_drive_init(gs_sim *s);
void gs_drive(gs_sim *s, uint64_t step, double *z, double *vz);
/* Zero the forces and torques of the touched grains, for the next step. */
void gs_clear_touched_forces(gs_sim *s);
/* Neighbour lists (gs_lists.c).  Some grain has moved more than skin/2
 * from its ref. */
int gs_lists_stale(const gs_sim *s);
/* A new pair list for grain i from its position now (its ref is reset):
 * the number of neighbours it gained, listed in s->nb_added; -1 when out of
 * memory. */
int gs_pair_refresh(gs_sim *s, uint32_t i);
/* A new scatterer list for grain i from its position now (its sref is
 * reset), or for each grain of list[0..n) that gs_scat_stale says needs one.
 * 0, or -1 out of memory. */
int gs_scat_refresh(gs_sim *s, uint32_t i);
int gs_scat_refresh_stale(gs_sim *s, const uint32_t *list, uint32_t n);
/* Start loading the scatterer grid around grain i, which will soon renew
 * its scatterer list (a hint: nothing changes). */
void gs_scat_prefetch(const gs_sim *s, uint32_t i);
/* Throw away the last step's touched flags and start a new touched list. */
void gs_touched_reset(gs_sim *s);
/* The touched grains have finite accelerations and spins; else s->fail. */
void gs_check_finite(gs_sim *s);

/* min and max that compile to one instruction (fmin and fmax are calls) */
static inline double gs_lo(double a, double b) { return a < b ? a : b; }
static inline double gs_hi(double a, double b) { return a > b ? a : b; }

/* nearbyint and floor in the default rounding mode, inline (without SSE4.1
 * they are library calls): adding and removing 1.5 2^52 leaves x rounded to
 * an integer, ties to even, for |x| < 2^51; larger values are integers. */
static inline double gs_round(double x)
{
    const double magic = 6755399441055744.0; /* 1.5 * 2^52 */
    if (!(x > -2251799813685248.0 && x < 2251799813685248.0)) return x;
    return (x + magic) - magic; /* not folded: C keeps IEEE order without -ffast-math */
}
static inline double gs_floor(double x)
{
    double r = gs_round(x);
    return r > x ? r - 1 : r;
}
/* x wrapped into [0, L) */
static inline double gs_wrap(double x, double L)
{
    double w = x - L * gs_floor(x / L);
    return w >= L ? 0 : w;
}
/* The cell, of n per side of width w (n w = L), that holds coordinate x. */
static inline int gs_cell_of(double x, double L, double w, int n)
{
    int c = (int)(gs_wrap(x, L) / w);
    return c >= n ? n - 1 : c;
}

/* Squared horizontal distance of grain i from ref. */
static inline double gs_moved2(const gs_sim *s, uint32_t i, const double ref[2])
{
    double dx = s->s.b[i].pos[0] - ref[0], dy = s->s.b[i].pos[1] - ref[1];
    return dx * dx + dy * dy;
}
/* Grain i has moved more than skin/2 from its pair list's ref, or (with
 * scatterers) skin_scat/2 from its scatterer list's. */
static inline int gs_pair_stale(const gs_sim *s, uint32_t i)
{
    return gs_moved2(s, i, s->g[i].ref) > 0.25 * s->skin * s->skin;
}
static inline int gs_scat_stale(const gs_sim *s, uint32_t i)
{
    return s->s.nsub && gs_moved2(s, i, s->g[i].sref) > 0.25 * s->skin_scat * s->skin_scat;
}

/* Where grain i is at step `step` and how fast it goes, when it is in free
 * flight from its anchor: the exact solution of the step's recurrence under
 * gravity alone, x0 + v0 tau + a tau^2 / 2 at tau = (step - anchor) dt. */
static inline void gs_flight(const gs_sim *s, uint32_t i, uint64_t step, double x[3], double v[3])
{
    const double *x0 = s->s.b[i].pos, *v0 = s->s.b[i].vel;
    double tau = (double)(step - s->g[i].anchor) * s->m.dt, g = s->m.gravity;
    x[0] = x0[0] + v0[0] * tau;
    x[1] = x0[1] + v0[1] * tau;
    x[2] = x0[2] + (v0[2] - 0.5 * g * tau) * tau;
    v[0] = v0[0];
    v[1] = v0[1];
    v[2] = v0[2] - g * tau;
}

/* Grain j's position and velocity now, asleep or not. */
static inline void gs_current(const gs_sim *s, uint32_t j, double x[3], double v[3])
{
    if (s->g[j].wake) {
        gs_flight(s, j, s->s.step, x, v);
        return;
    }
    for (int c = 0; c < 3; c++) {
        x[c] = s->s.b[j].pos[c];
        v[c] = s->s.b[j].vel[c];
    }
}

/* Seconds grain i is certain to touch nothing, from now (gs_freeflight.c):
 * (floor at height zf, moving at vzf) plates and scatterers alone; and those with the neighbours in free flight
 * at their present velocities. */
double gs_wall_free_time(const gs_sim *s, uint32_t i, double zf, double vzf);
double gs_free_time(const gs_sim *s, uint32_t i, double zf, double vzf);
/* The jump integrator's: the neighbours bounded either way (see the source);
 * *relies is set when the certificate holds only while the neighbours now in
 * free flight stay so. */
double gs_jump_free_time(const gs_sim *s, uint32_t i, double zf, double vzf, int *relies);

#endif

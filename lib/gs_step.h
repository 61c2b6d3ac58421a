/* gs_step.h -- what the simulator's files share inside the library: the
 * integrators' steps, the force kernel (gs_force.c), the per-grain Verlet
 * update, the floor's motion, the lists and the certificates.  Internal to
 * the simulator: tools use gs_sim.h only. */
#ifndef GS_STEP_H
#define GS_STEP_H

#include <math.h>

#include "gs_sim.h"

/* The integrators' steps: plain and skip (gs_plain.c), jump (gs_jump.c);
 * gs_sim_step chooses by s->integrator.  gs_plain_forces is the force pass
 * over the grains due a search, which gs_sim_prime also uses. */
int gs_plain_step(gs_sim *s);
void gs_plain_forces(gs_sim *s);
int gs_jump_step(gs_sim *s);
/* Rebuild the jump integrator's queue and awake list from each grain's wake
 * step (after a checkpoint was restored). */
void gs_jump_restore(gs_sim *s);
/* After a step of the skip integrator: refresh the free-flight certificates
 * (gs_freeflight.c). */
void gs_freeflight_update(gs_sim *s);

/* Rebuild the neighbour lists only (after restoring a checkpointed state,
 * whose accelerations are already known).  0, or -1 when out of memory. */
int gs_sim_build_lists(gs_sim *s);
/* Rebuild the neighbour lists from the positions saved at their last build
 * (each grain's g[i].ref), as they were then: a resumed jump run must go on with the same
 * lists, since its rounding depends on when they are rebuilt.  0, or -1. */
int gs_sim_restore_lists(gs_sim *s);

/* The force kernel both integrators share (gs_force.c). */
/* Contacts of grain i with the plates and its listed scatterers, at floor
 * height zf and floor speed vzf; forces and torques added, contacts noted. */
void gs_walls(gs_sim *s, uint32_t i, double zf, double vzf);
/* The contact of the pair (i, e->j), if any. */
void gs_pair(gs_sim *s, uint32_t i, const gs_pair_entry *e);
/* The step's update (doc/model.md "Integration"), written once, for one
 * grain; the plain step applies it over every grain in loops the compiler
 * vectorises, the jump step to its awake grains:
 *   move:    x += v dt + a dt^2/2, v* = v + a dt
 *   spin:    w* = w + alpha dt
 *   correct: v += (a + a_new) dt/2, a = a_new (a_new_z = F_z/m - g), and
 *            the same for the spin with alpha_new = T/I. */
static inline void gs_verlet_move(gs_body *b, gs_work *wk, double dt, double hdt2)
{
    for (int c = 0; c < 3; c++) {
        b->pos[c] += b->vel[c] * dt + b->acc[c] * hdt2;
        wk->vstar[c] = b->vel[c] + b->acc[c] * dt;
    }
}
static inline void gs_verlet_spin(const gs_spin *w, gs_work *wk, double dt)
{
    for (int c = 0; c < 3; c++) wk->wstar[c] = w->omega[c] + w->alpha[c] * dt;
}
static inline void gs_verlet_correct_z(gs_body *b, const gs_work *wk, double hdt, double im, double g)
{
    double an = wk->force[2] * im - g;
    b->vel[2] += (b->acc[2] + an) * hdt;
    b->acc[2] = an;
}
static inline void gs_verlet_correct_xy(gs_body *b, const gs_work *wk, double hdt, double im)
{
    for (int c = 0; c < 2; c++) {
        double an = wk->force[c] * im;
        b->vel[c] += (b->acc[c] + an) * hdt;
        b->acc[c] = an;
    }
}
static inline void gs_verlet_correct_spin(gs_spin *w, const gs_work *wk, double hdt, double iI)
{
    for (int c = 0; c < 3; c++) {
        double aln = wk->torque[c] * iI;
        w->omega[c] += (w->alpha[c] + aln) * hdt;
        w->alpha[c] = aln;
    }
}
/* Move grain i and predict its velocity and spin. */
static inline void gs_predict_one(gs_sim *s, uint32_t i)
{
    double dt = s->m.dt;
    gs_verlet_move(&s->s.b[i], &s->wk[i], dt, 0.5 * dt * dt);
    if (s->m.any_friction) gs_verlet_spin(&s->s.w[i], &s->wk[i], dt);
}
/* Correct grain i: x and y, z too when with_z (the plain step corrects z
 * of every grain in a loop of its own), and the spin when there is
 * friction. */
static inline void gs_correct_one(gs_sim *s, uint32_t i, double hdt, double im, double iI, double g, int with_z)
{
    gs_verlet_correct_xy(&s->s.b[i], &s->wk[i], hdt, im);
    if (with_z) gs_verlet_correct_z(&s->s.b[i], &s->wk[i], hdt, im, g);
    if (s->m.any_friction) gs_verlet_correct_spin(&s->s.w[i], &s->wk[i], hdt, iI);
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
/* The jump integrator's: tw, the plates' and scatterers' bound
 * (gs_wall_free_time, or one still holding from earlier in the same
 * flight), with the neighbours bounded either way (see the source); *relies
 * is set when the certificate holds only while the neighbours now in free
 * flight stay so. */
double gs_jump_free_time(const gs_sim *s, uint32_t i, double tw, double vzf, int *relies);

#endif

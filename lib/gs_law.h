/* gs_law.h -- the contact law of doc/model.md, everything of it in one
 * place: its constants from (t_n, e_n), the force of one contact, the
 * elastic energy a contact holds, the largest stable time step, and the
 * restitution the clamped force really produces (gs_law.c).  A new law
 * (Hertz-Mindlin, say) would be one such pair of files and the line of
 * gs_model_derive that selects it.
 *
 * The force is inline because it sits in the innermost loop of the simulator.  The caller
 * gives the geometry (overlap, unit normal pointing from the other body to
 * grain i) and the velocity of i's contact point relative to the other
 * body's; the law gives the force on i and the torque on i.  For two grains
 * the other grain gets -F and the same torque (doc/model.md "Contacts").
 */
#ifndef GS_LAW_H
#define GS_LAW_H

#include <math.h>

#include "gs_model.h"

/* Linear spring-dashpot clamped to be repulsive, F_n = max(0, kappa xi +
 * gamma xi_dot) n with xi_dot = -(v_rel . n); dynamic Coulomb friction
 * F_t = -mu |F_n| v_t / |v_t|, capped (GS_FRICTION_CAPPED) by a viscous force
 * c m_t |v_t| / dt that would remove the fraction c of the sliding velocity
 * in one step.  With the velocity predictor the slip then relaxes by the
 * factor ~(1 - c) a step; c = 1 would leave an undamped mode that flips the
 * force every step, and a grain with k contacts multiplies the gain by up to
 * about k (2.8 in the hollow of three scatterers), so c = GS_FRICTION_C
 * keeps every case damped.  Torque on i: (-R n) x F_t.  Adds to F and T;
 * returns |F_n| (0 when the bodies do not push), which rolling resistance
 * (gs_rolling) scales with. */
static inline double gs_contact(const gs_model *m, int type, double xi, const double n[3], const double vrel[3],
                              double F[3], double T[3])
{
    double vn = vrel[0] * n[0] + vrel[1] * n[1] + vrel[2] * n[2];
    double fn = m->kappa[type] * xi;
    if (m->gamma[type] != 0) fn -= m->gamma[type] * vn; /* no damping term for e_n = 1 */
    if (fn <= 0) return 0; /* the clamp: a contact never pulls */
    F[0] += fn * n[0];
    F[1] += fn * n[1];
    F[2] += fn * n[2];
    double mu = m->mu[type];
    if (mu <= 0) return fn;
    double vt[3] = {vrel[0] - vn * n[0], vrel[1] - vn * n[1], vrel[2] - vn * n[2]};
    double vts2 = vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2];
    if (vts2 == 0) return fn;
    double ft = mu * fn, s; /* F_t = s v_t */
    /* Capped, |F_t| = min(mu F_n, k |v_t|) with k = c m_t / dt: where the
     * cap holds (most contacts: slow slip) s = -k, and the comparison on
     * squares needs no root; only Coulomb sliding pays for |v_t|. */
    double k = m->slip_gain[type];
    if (m->friction == GS_FRICTION_CAPPED && ft * ft > k * k * vts2)
        s = -k;
    else
        s = -ft / sqrt(vts2);
    double Ft[3] = {s * vt[0], s * vt[1], s * vt[2]};
    F[0] += Ft[0];
    F[1] += Ft[1];
    F[2] += Ft[2];
    /* T = (-R n) x F_t */
    double R = m->radius;
    T[0] += -R * (n[1] * Ft[2] - n[2] * Ft[1]);
    T[1] += -R * (n[2] * Ft[0] - n[0] * Ft[2]);
    T[2] += -R * (n[0] * Ft[1] - n[1] * Ft[0]);
    return fn;
}

/* Rolling resistance: a constant directional torque against the relative
 * rolling spin w_r (the part of w_rel = w_i - w_j, or w_i against a fixed
 * body, in the contact plane), M_r = -mu_r R_r |F_n| w_r / |w_r| (Ai, Chen,
 * Rotter and Ooi, Powder Technology 206, 269 (2011), model A; LIGGGHTS's
 * rolling_friction cdt; the sliding regime of LAMMPS's rolling sds), with
 * R_r = R_i R_j / (R_i + R_j) the rolling radius (m->roll_radius).  Why this
 * model (doc/model.md "Rolling resistance"): one parameter, no contact
 * history (the simulator keeps none), and dissipative by construction: its
 * power M_r . w_rel = -|M_r| |w_r| <= 0, so it cannot break the jump
 * integrator's energy bound.  Near w_r = 0 the pure law would reverse the
 * torque every step; capped (GS_FRICTION_CAPPED) as the sliding friction
 * is, |M_r| <= k |w_r| with k = c I_r / dt (m->roll_gain), it removes at
 * most the fraction c of the rolling spin in a step, and the spin relaxes
 * to zero without crossing it.  fn is gs_contact's |F_n|; w_rel the
 * relative spin; adds i's torque to T (for two grains the other gets
 * -M_r). */
static inline void gs_rolling(const gs_model *m, int type, double fn, const double n[3], const double wrel[3],
                              double T[3])
{
    double wn = wrel[0] * n[0] + wrel[1] * n[1] + wrel[2] * n[2];
    double wr[3] = {wrel[0] - wn * n[0], wrel[1] - wn * n[1], wrel[2] - wn * n[2]};
    double wr2 = wr[0] * wr[0] + wr[1] * wr[1] + wr[2] * wr[2];
    if (wr2 == 0 || fn <= 0) return;
    double M = m->mu_roll[type] * m->roll_radius[type] * fn, k = m->roll_gain[type], s; /* M_r = s w_r */
    if (m->friction == GS_FRICTION_CAPPED && M * M > k * k * wr2)
        s = -k;
    else
        s = -M / sqrt(wr2);
    T[0] += s * wr[0];
    T[1] += s * wr[1];
    T[2] += s * wr[2];
}

/* The constants of contact type k from its t_n, e_n and effective mass:
 * kappa = m_eff (pi^2 + ln^2 e_n) / t_n^2, gamma = -2 m_eff ln(e_n) / t_n
 * (doc/model.md "Contacts"). */
void gs_law_constants(gs_model *m, int k);

/* The elastic energy a contact of type k holds at overlap xi: kappa xi^2 / 2. */
static inline double gs_law_energy(const gs_model *m, int k, double xi) { return 0.5 * m->kappa[k] * xi * xi; }

/* Largest stable time step of the step (gs_sim.h) for contact type k: the
 * linear map of (x, v, a) that velocity Verlet with the velocity predictor v*
 * = v + a dt makes of a damped oscillator has spectral radius 1 at
 * (2/w0)(sqrt(1+4z^2) - 2z), w0 = sqrt(kappa/m_eff), z = gamma / (2
 * sqrt(kappa m_eff)).  (The central-difference limit (2/w0)(sqrt(1+z^2) - z)
 * is larger: the predictor damps with a velocity half a step late.) */
double gs_dt_limit(const gs_model *m, int k);

/* The clamped linear spring-dashpot, solved exactly (Schwager and Poeschel,
 * Granular Matter 9, 465, 2007): for a contact of collision time tn and
 * nominal restitution en, the restitution really produced and the duration
 * of the contact (until the force, clamped to be repulsive, first vanishes).
 * Independent of the effective mass. */
void gs_clamped_restitution(double tn, double en, double *e_real, double *duration);
/* The nominal en for which the clamped model gives e_real; -1 if e_real is
 * not reachable (it must lie in (e_min, 1], e_min about 0.135... see
 * gransim(1)). */
double gs_nominal_for_real(double tn, double e_real);

#endif

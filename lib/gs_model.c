/* gs_model.c -- the constants derived from the parameters: masses, the
 * drive, and each contact type's (from the law, gs_law.c). */
#include <math.h>
#include <stddef.h>

#include "gs_law.h"
#include "gs_model.h"

void gs_model_derive(gs_model *m)
{
    m->radius = m->sigma / 2;
    m->mass = m->density * GS_PI * m->sigma * m->sigma * m->sigma / 6;
    m->inertia = m->mass * m->sigma * m->sigma / 10; /* solid sphere: 2/5 m R^2 */
    m->w = 2 * GS_PI * m->freq;
    m->rc_scat = (m->sigma + m->sigma_hs) / 2;
    m->any_friction = m->any_rolling = 0;
    double R = m->radius, rh = m->sigma_hs / 2;
    for (int k = 0; k < GS_NTYPES; k++) {
        /* m_eff: two equal spheres m/2; a sphere on a fixed body m */
        m->meff[k] = k == GS_SPHERE ? m->mass / 2 : m->mass;
        /* tangential effective mass at the contact point, with rolling:
         * 1/m_t = sum over moving bodies of 1/m + R^2/I = 3.5/m per sphere */
        m->mt[k] = k == GS_SPHERE ? m->mass / 7 : m->mass / 3.5;
        m->slip_gain[k] = GS_FRICTION_C * m->mt[k] / m->dt;
        gs_law_constants(m, k);
        /* rolling: the radius of the contact's relative rolling, R_i R_j /
         * (R_i + R_j) as LAMMPS and Ai et al. take it (a plate's radius is
         * infinite), and the inertia of its relative spin, I for a grain on
         * a fixed body, I/2 for two grains (each spins by M dt / I the
         * other way) */
        m->roll_radius[k] = k == GS_SPHERE ? R / 2 : k == GS_SCATTERER ? R * rh / (R + rh) : R;
        double Ir = k == GS_SPHERE ? m->inertia / 2 : m->inertia;
        m->roll_gain[k] = GS_FRICTION_C * Ir / m->dt;
        if (m->mu[k] > 0 || m->mu_roll[k] > 0) m->any_friction = 1;
        if (m->mu_roll[k] > 0) m->any_rolling = 1;
    }
}


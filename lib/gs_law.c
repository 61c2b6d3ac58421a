/* gs_law.c -- the linear spring-dashpot law's constants, stability limit
 * and exact restitution (gs_law.h). */
#include <math.h>
#include <stddef.h>

#include "gs_law.h"

void gs_law_constants(gs_model *m, int k)
{
    double le = log(m->en[k]);
    m->kappa[k] = m->meff[k] * (GS_PI * GS_PI + le * le) / (m->tn * m->tn);
    m->gamma[k] = -2 * m->meff[k] * le / m->tn;
}

double gs_dt_limit(const gs_model *m, int k)
{
    double w0 = sqrt(m->kappa[k] / m->meff[k]);
    double z = m->gamma[k] / (2 * sqrt(m->kappa[k] * m->meff[k]));
    return 2 / w0 * (sqrt(1 + 4 * z * z) - 2 * z);
}


/* With beta = gamma / (2 m_eff) = -ln(e_n)/t_n and omega = pi/t_n, the
 * overlap is xi(t) = (v0/omega) e^(-beta t) sin(omega t) and the force
 * kappa xi + gamma xi' vanishes first at omega t_c = pi - atan2(2 beta omega,
 * omega^2 - beta^2); after that the clamped force is zero and the bodies
 * separate at the speed they had then. */
void gs_clamped_restitution(double tn, double en, double *e_real, double *duration)
{
    double beta = -log(en) / tn, omega = GS_PI / tn;
    double tc = (GS_PI - atan2(2 * beta * omega, omega * omega - beta * beta)) / omega;
    double ep = exp(-beta * tc) * (cos(omega * tc) - beta / omega * sin(omega * tc));
    if (e_real) *e_real = -ep;
    if (duration) *duration = tc;
}

double gs_nominal_for_real(double tn, double e_real)
{
    if (!(e_real > 0) || e_real > 1) return -1;
    if (e_real == 1) return 1;
    /* e_real(e_n) rises monotonically from its e_n -> 0 limit to 1: bisect
     * in ln e_n over a range wide enough for any physical request */
    double lo = log(1e-12), hi = 0, elo;
    gs_clamped_restitution(tn, exp(lo), &elo, NULL);
    if (e_real <= elo) return -1;
    for (int i = 0; i < 200 && hi - lo > 1e-15; i++) {
        double mid = (lo + hi) / 2, e;
        gs_clamped_restitution(tn, exp(mid), &e, NULL);
        if (e < e_real) lo = mid;
        else hi = mid;
    }
    return exp((lo + hi) / 2);
}

/* gs_force.c -- the contact forces both integrators share: a pair of
 * grains, a grain and the plates and its listed scatterers, the bookkeeping
 * of who was touched (counters, overlap guard, what the jump integrator's
 * energy bound needs), and the checks after a step.  The contact law itself
 * is lib/gs_law.h; the integrators (gs_plain.c, gs_jump.c) decide which
 * grains to look at.
 */
#include <math.h>
#include <string.h>

#include "gs_law.h"
#include "gs_sim.h"
#include "gs_step.h"

/* Record a contact for the counters and the overlap guard. */
static int note(gs_sim *s, int type, double xi, uint32_t i, uint32_t j)
{
    s->c.contacts[type]++;
    if (xi > s->c.max_overlap[type]) s->c.max_overlap[type] = xi;
    if (!s->g[i].touched) s->g[i].touched = 1, s->eel[i] = 0, s->tlist[s->ntouched++] = i;
    if (type == GS_SPHERE && !s->g[j].touched) s->g[j].touched = 1, s->eel[j] = 0, s->tlist[s->ntouched++] = j;
    if (s->integrator == GS_JUMP) { /* what the jump integrator's energy bound needs (gs_freeflight.c) */
        if (type == GS_SPHERE) s->g[i].unbounded = s->g[j].unbounded = 1;
        else s->eel[i] += gs_law_energy(&s->m, type, xi);
        /* friction on the centre's velocity spins a grain up past rolling
         * and so can add energy (doc/model.md): the energy bound fails for
         * it as for a grain-grain contact */
        if (type >= GS_FLOOR && s->m.plate_friction == GS_PLATE_CENTRE) s->g[i].unbounded = 1;
    }
    if (xi > s->max_overlap_frac * s->m.sigma && !s->fail.code) {
        s->fail = (gs_failure){GS_EOVERLAP, s->s.step, i, j, type, xi};
        return 1;
    }
    return 0;
}

void gs_pair(gs_sim *s, uint32_t i, const gs_pair_entry *e)
{
    const gs_model *m = &s->m;
    uint32_t j = e->j;
    const double *pi = s->s.b[i].pos, *pj = s->s.b[j].pos;
    double d[3] = {pi[0] - pj[0] - e->ox, pi[1] - pj[1] - e->oy, pi[2] - pj[2]};
    double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if (r2 >= m->sigma * m->sigma) return;
    double r = sqrt(r2), xi = m->sigma - r;
    if (r == 0) return; /* coincident centres: no normal; the overlap guard fires */
    double ir = 1 / r, nrm[3] = {d[0] * ir, d[1] * ir, d[2] * ir};
    const double *vi = s->wk[i].vstar, *vj = s->wk[j].vstar;
    const double *wi = s->wk[i].wstar, *wj = s->wk[j].wstar;
    double R = m->radius;
    /* v_rel = v_i - v_j - R (w_i + w_j) x n */
    double ws[3] = {wi[0] + wj[0], wi[1] + wj[1], wi[2] + wj[2]};
    double vrel[3] = {vi[0] - vj[0] - R * (ws[1] * nrm[2] - ws[2] * nrm[1]),
                      vi[1] - vj[1] - R * (ws[2] * nrm[0] - ws[0] * nrm[2]),
                      vi[2] - vj[2] - R * (ws[0] * nrm[1] - ws[1] * nrm[0])};
    double F[3] = {0, 0, 0}, T[3] = {0, 0, 0};
    double fn = gs_contact(m, GS_SPHERE, xi, nrm, vrel, F, T);
    for (int c = 0; c < 3; c++) {
        s->wk[i].force[c] += F[c];
        s->wk[j].force[c] -= F[c];
        s->wk[i].torque[c] += T[c];
        s->wk[j].torque[c] += T[c];
    }
    if (m->mu_roll[GS_SPHERE] > 0) { /* against the relative spin w_i - w_j: j gets the opposite torque */
        double wrel[3] = {wi[0] - wj[0], wi[1] - wj[1], wi[2] - wj[2]}, Tr[3] = {0, 0, 0};
        gs_rolling(m, GS_SPHERE, fn, nrm, wrel, Tr);
        for (int c = 0; c < 3; c++) s->wk[i].torque[c] += Tr[c], s->wk[j].torque[c] -= Tr[c];
    }
    note(s, GS_SPHERE, xi, i, j);
}

/* Contacts of grain i with the floor, the ceiling and the scatterers. */
void gs_walls(gs_sim *s, uint32_t i, double zf, double vzf)
{
    const gs_model *m = &s->m;
    const double *x = s->s.b[i].pos, *v = s->wk[i].vstar, *w = s->wk[i].wstar;
    double *F = s->wk[i].force, *T = s->wk[i].torque;
    double R = m->radius;
    double h = x[2] - zf; /* height above the floor plane */
    /* the plates' friction acts on the contact point's velocity, or on the
     * centre's (GS_PLATE_CENTRE: R w x n left out) */
    double Rp = m->plate_friction == GS_PLATE_CENTRE ? 0 : R;
    if (h < R) {
        double n[3] = {0, 0, 1};
        /* v_rel = v - R w x n - (0, 0, vzf); w x n = (w_y, -w_x, 0) */
        double vrel[3] = {v[0] - Rp * w[1], v[1] + Rp * w[0], v[2] - vzf};
        double fn = gs_contact(m, GS_FLOOR, R - h, n, vrel, F, T);
        if (m->mu_roll[GS_FLOOR] > 0) gs_rolling(m, GS_FLOOR, fn, n, w, T); /* the plates do not spin */
        note(s, GS_FLOOR, R - h, i, 0);
    }
    double hc = zf + m->gap - x[2];
    if (hc < R) {
        double n[3] = {0, 0, -1};
        double vrel[3] = {v[0] + Rp * w[1], v[1] - Rp * w[0], v[2] - vzf};
        double fn = gs_contact(m, GS_CEILING, R - hc, n, vrel, F, T);
        if (m->mu_roll[GS_CEILING] > 0) gs_rolling(m, GS_CEILING, fn, n, w, T);
        note(s, GS_CEILING, R - hc, i, 0);
    }
    if (h >= m->rc_scat || s->s.nsub == 0) return;
    /* scatterers: a grain this low may touch those of its list */
    double rc2 = m->rc_scat * m->rc_scat;
    const gs_scat_entry *list = s->scat + (size_t)i * s->scat_cap;
    for (uint32_t q = 0; q < s->g[i].scat_count; q++) {
        double d[3] = {x[0] - list[q].x, x[1] - list[q].y, h};
        double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (r2 >= rc2) continue;
        double r = sqrt(r2), xi = m->rc_scat - r;
        double ir = 1 / r, n[3] = {d[0] * ir, d[1] * ir, d[2] * ir};
        double vrel[3] = {v[0] - R * (w[1] * n[2] - w[2] * n[1]), v[1] - R * (w[2] * n[0] - w[0] * n[2]),
                          v[2] - R * (w[0] * n[1] - w[1] * n[0]) - vzf};
        double fn = gs_contact(m, GS_SCATTERER, xi, n, vrel, F, T);
        if (m->mu_roll[GS_SCATTERER] > 0) gs_rolling(m, GS_SCATTERER, fn, n, w, T);
        note(s, GS_SCATTERER, xi, i, list[q].k);
    }
}

/* Forces and torques are zero except where the last step touched (correct()
 * cleared those); the touched flags are cleared by the list. */
void gs_touched_reset(gs_sim *s)
{
    for (uint32_t q = 0; q < s->ntouched; q++) s->g[s->tlist[q]].touched = s->g[s->tlist[q]].unbounded = 0;
    memcpy(s->prev_tlist, s->tlist, s->ntouched * sizeof(uint32_t));
    s->nprev = s->ntouched;
    s->ntouched = 0;
}

void gs_clear_touched_forces(gs_sim *s)
{
    for (uint32_t q = 0; q < s->ntouched; q++) {
        gs_work *w = &s->wk[s->tlist[q]];
        w->force[0] = w->force[1] = w->force[2] = 0;
        w->torque[0] = w->torque[1] = w->torque[2] = 0;
    }
}

/* Only a contact can make a force non-finite: check the touched grains. */
void gs_check_finite(gs_sim *s)
{
    for (uint32_t q = 0; q < s->ntouched && !s->fail.code; q++) {
        uint32_t i = s->tlist[q];
        if (!gs_grain_finite(s, i)) s->fail = (gs_failure){GS_ENAN, s->s.step, i, i, -1, 0};
    }
}


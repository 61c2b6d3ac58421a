/* gs_sim.c -- the step of MODEL.md, read top to bottom as the algorithm:
 * move, predict, find contacts, sum forces, correct.
 *
 * Contact search skips what a scene does not need: the scatterer grid is
 * looked at only by grains low enough to touch a scatterer, plates only by
 * grains within a radius of them, and friction and rotation cost nothing when
 * every mu is zero (gs_contact returns before the tangential part).  Grain
 * pairs come from a cell list rebuilt each step (O(N)); the scatterers sit in
 * a fixed grid in the floor's frame, where they do not move.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gs_contact.h"
#include "gs_sim.h"

static double wrap(double x, double L)
{
    double w = x - L * floor(x / L);
    return w >= L ? 0 : w;
}

static void *xcalloc(size_t n, size_t size, int *bad)
{
    void *p = calloc(n ? n : 1, size);
    if (!p) *bad = 1;
    return p;
}

int gs_sim_init(gs_sim *s)
{
    uint32_t n = s->s.n, nsub = s->s.nsub;
    int bad = 0;
    s->force = xcalloc(3 * (size_t)n, sizeof(double), &bad);
    s->torque = xcalloc(3 * (size_t)n, sizeof(double), &bad);
    s->vstar = xcalloc(3 * (size_t)n, sizeof(double), &bad);
    s->wstar = xcalloc(3 * (size_t)n, sizeof(double), &bad);
    s->touched = xcalloc(n, 1, &bad);
    s->cell_next = xcalloc(n, sizeof(uint32_t), &bad);
    s->cell_of = xcalloc(n, sizeof(uint32_t), &bad);
    /* Grain cells: at least the contact distance sigma wide; with fewer than
     * 3 per side the stencil would see a cell twice, so use all pairs. */
    double L = s->m.L;
    s->nc = (int)floor(L / s->m.sigma);
    if (s->nc < 3) s->nc = 0;
    s->cell = s->nc ? L / s->nc : L;
    s->cell_start = xcalloc(s->nc ? (size_t)s->nc * s->nc : 1, sizeof(uint32_t), &bad);
    /* Scatterer grid: cells at least the sphere-scatterer contact distance. */
    s->ns = (int)floor(L / s->m.rc_scat);
    if (s->ns < 3) s->ns = 1;
    s->scell = L / s->ns;
    size_t ncell = (size_t)s->ns * s->ns;
    s->sgrid_start = xcalloc(ncell + 1, sizeof(uint32_t), &bad);
    s->sgrid_index = xcalloc(nsub, sizeof(uint32_t), &bad);
    if (bad) return -1;
    /* counting sort of scatterers by cell */
    uint32_t *count = calloc(ncell + 1, sizeof(uint32_t));
    if (!count) return -1;
    for (uint32_t k = 0; k < nsub; k++) {
        int cx = (int)(wrap(s->s.sub[2 * k], L) / s->scell), cy = (int)(wrap(s->s.sub[2 * k + 1], L) / s->scell);
        if (cx >= s->ns) cx = s->ns - 1;
        if (cy >= s->ns) cy = s->ns - 1;
        count[(size_t)cy * s->ns + cx + 1]++;
    }
    for (size_t c = 0; c < ncell; c++) count[c + 1] += count[c];
    memcpy(s->sgrid_start, count, (ncell + 1) * sizeof(uint32_t));
    for (uint32_t k = 0; k < nsub; k++) {
        int cx = (int)(wrap(s->s.sub[2 * k], L) / s->scell), cy = (int)(wrap(s->s.sub[2 * k + 1], L) / s->scell);
        if (cx >= s->ns) cx = s->ns - 1;
        if (cy >= s->ns) cy = s->ns - 1;
        s->sgrid_index[count[(size_t)cy * s->ns + cx]++] = k;
    }
    free(count);
    return 0;
}

void gs_sim_free(gs_sim *s)
{
    free(s->force);
    free(s->torque);
    free(s->vstar);
    free(s->wstar);
    free(s->touched);
    free(s->cell_start);
    free(s->cell_next);
    free(s->cell_of);
    free(s->sgrid_start);
    free(s->sgrid_index);
}

/* Record a contact for the counters and the overlap guard. */
static int note(gs_sim *s, int type, double xi, uint32_t i, uint32_t j)
{
    s->c.contacts[type]++;
    if (xi > s->c.max_overlap[type]) s->c.max_overlap[type] = xi;
    s->touched[i] = 1;
    if (type == GS_SPHERE) s->touched[j] = 1;
    if (xi > s->max_overlap_frac * s->m.sigma && !s->fail.code) {
        s->fail = (gs_failure){GS_EOVERLAP, s->s.step, i, j, type, xi};
        return 1;
    }
    return 0;
}

static void bin_grains(gs_sim *s)
{
    int nc = s->nc;
    const double *x = s->s.pos;
    uint32_t n = s->s.n;
    const uint32_t none = UINT32_MAX;
    for (int c = 0; c < nc * nc; c++) s->cell_start[c] = none;
    for (uint32_t i = n; i-- > 0;) {
        int cx = (int)(wrap(x[3 * i], s->m.L) / s->cell), cy = (int)(wrap(x[3 * i + 1], s->m.L) / s->cell);
        if (cx >= nc) cx = nc - 1;
        if (cy >= nc) cy = nc - 1;
        uint32_t c = (uint32_t)(cy * nc + cx);
        s->cell_of[i] = c;
        s->cell_next[i] = s->cell_start[c];
        s->cell_start[c] = i;
    }
}

static void pair(gs_sim *s, uint32_t i, uint32_t j)
{
    const gs_model *m = &s->m;
    const double *x = s->s.pos;
    double d[3] = {x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]};
    d[0] -= m->L * nearbyint(d[0] / m->L);
    d[1] -= m->L * nearbyint(d[1] / m->L);
    double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if (r2 >= m->sigma * m->sigma) return;
    double r = sqrt(r2), xi = m->sigma - r;
    if (r == 0) return; /* coincident centres: no normal; the overlap guard fires */
    double nrm[3] = {d[0] / r, d[1] / r, d[2] / r};
    const double *vi = &s->vstar[3 * i], *vj = &s->vstar[3 * j];
    const double *wi = &s->wstar[3 * i], *wj = &s->wstar[3 * j];
    double R = m->radius;
    /* v_rel = v_i - v_j - R (w_i + w_j) x n */
    double ws[3] = {wi[0] + wj[0], wi[1] + wj[1], wi[2] + wj[2]};
    double vrel[3] = {vi[0] - vj[0] - R * (ws[1] * nrm[2] - ws[2] * nrm[1]),
                      vi[1] - vj[1] - R * (ws[2] * nrm[0] - ws[0] * nrm[2]),
                      vi[2] - vj[2] - R * (ws[0] * nrm[1] - ws[1] * nrm[0])};
    double F[3] = {0, 0, 0}, T[3] = {0, 0, 0};
    gs_contact(m, GS_SPHERE, xi, nrm, vrel, F, T);
    for (int c = 0; c < 3; c++) {
        s->force[3 * i + c] += F[c];
        s->force[3 * j + c] -= F[c];
        s->torque[3 * i + c] += T[c];
        s->torque[3 * j + c] += T[c];
    }
    note(s, GS_SPHERE, xi, i, j);
}

static void grain_pairs(gs_sim *s)
{
    uint32_t n = s->s.n;
    if (!s->nc) {
        for (uint32_t i = 0; i < n; i++)
            for (uint32_t j = i + 1; j < n; j++) pair(s, i, j);
        return;
    }
    bin_grains(s);
    int nc = s->nc;
    /* half-shell stencil: own cell (j after i), then 4 of the 8 neighbours */
    static const int off[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};
    for (int cy = 0; cy < nc; cy++)
        for (int cx = 0; cx < nc; cx++) {
            uint32_t c = (uint32_t)(cy * nc + cx);
            for (uint32_t i = s->cell_start[c]; i != UINT32_MAX; i = s->cell_next[i]) {
                for (uint32_t j = s->cell_next[i]; j != UINT32_MAX; j = s->cell_next[j]) pair(s, i, j);
                for (int k = 0; k < 4; k++) {
                    int ox = cx + off[k][0], oy = cy + off[k][1];
                    ox = (ox + nc) % nc;
                    oy = (oy + nc) % nc;
                    for (uint32_t j = s->cell_start[oy * nc + ox]; j != UINT32_MAX; j = s->cell_next[j]) pair(s, i, j);
                }
            }
        }
}

/* Contacts of grain i with the floor, the ceiling and the scatterers. */
static void walls(gs_sim *s, uint32_t i, double zf, double vzf)
{
    const gs_model *m = &s->m;
    const double *x = &s->s.pos[3 * i], *v = &s->vstar[3 * i], *w = &s->wstar[3 * i];
    double *F = &s->force[3 * i], *T = &s->torque[3 * i];
    double R = m->radius;
    double h = x[2] - zf; /* height above the floor plane */
    if (h < R) {
        double n[3] = {0, 0, 1};
        /* v_rel = v - R w x n - (0, 0, vzf); w x n = (w_y, -w_x, 0) */
        double vrel[3] = {v[0] - R * w[1], v[1] + R * w[0], v[2] - vzf};
        gs_contact(m, GS_FLOOR, R - h, n, vrel, F, T);
        note(s, GS_FLOOR, R - h, i, 0);
    }
    double hc = zf + m->gap - x[2];
    if (hc < R) {
        double n[3] = {0, 0, -1};
        double vrel[3] = {v[0] + R * w[1], v[1] - R * w[0], v[2] - vzf};
        gs_contact(m, GS_CEILING, R - hc, n, vrel, F, T);
        note(s, GS_CEILING, R - hc, i, 0);
    }
    if (h >= m->rc_scat || s->s.nsub == 0) return;
    /* scatterers: a grain this low may touch those within rc horizontally */
    double L = m->L, rc2 = m->rc_scat * m->rc_scat;
    double xw = wrap(x[0], L), yw = wrap(x[1], L);
    int ns = s->ns;
    int cx = (int)(xw / s->scell), cy = (int)(yw / s->scell);
    if (cx >= ns) cx = ns - 1;
    if (cy >= ns) cy = ns - 1;
    int span = ns >= 3 ? 1 : 0;
    for (int dy = -span; dy <= span; dy++)
        for (int dx = -span; dx <= span; dx++) {
            int gx = (cx + dx + ns) % ns, gy = (cy + dy + ns) % ns;
            size_t g = (size_t)gy * ns + gx;
            for (uint32_t q = s->sgrid_start[g]; q < s->sgrid_start[g + 1]; q++) {
                uint32_t k = s->sgrid_index[q];
                double d[3] = {xw - s->s.sub[2 * k], yw - s->s.sub[2 * k + 1], h};
                d[0] -= L * nearbyint(d[0] / L);
                d[1] -= L * nearbyint(d[1] / L);
                double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if (r2 >= rc2) continue;
                double r = sqrt(r2), xi = m->rc_scat - r;
                double n[3] = {d[0] / r, d[1] / r, d[2] / r};
                double vrel[3] = {v[0] - R * (w[1] * n[2] - w[2] * n[1]), v[1] - R * (w[2] * n[0] - w[0] * n[2]),
                                  v[2] - R * (w[0] * n[1] - w[1] * n[0]) - vzf};
                gs_contact(m, GS_SCATTERER, xi, n, vrel, F, T);
                note(s, GS_SCATTERER, xi, i, k);
            }
        }
}

/* Forces and torques at time t from positions s->s.pos and predicted
 * velocities vstar, wstar. */
static void forces(gs_sim *s, double t)
{
    uint32_t n = s->s.n;
    const gs_model *m = &s->m;
    memset(s->force, 0, 3 * (size_t)n * sizeof(double));
    memset(s->torque, 0, 3 * (size_t)n * sizeof(double));
    memset(s->touched, 0, n);
    double zf = gs_floor_z(m, t), vzf = gs_floor_vz(m, t);
    for (uint32_t i = 0; i < n; i++) walls(s, i, zf, vzf);
    grain_pairs(s);
    uint64_t touched = 0;
    for (uint32_t i = 0; i < n; i++) touched += s->touched[i];
    s->c.grain_steps_in_contact += touched;
    s->c.grain_steps += n;
}

int gs_sim_prime(gs_sim *s)
{
    uint32_t n = s->s.n;
    memcpy(s->vstar, s->s.vel, 3 * (size_t)n * sizeof(double));
    memcpy(s->wstar, s->s.omega, 3 * (size_t)n * sizeof(double));
    forces(s, (double)s->s.step * s->m.dt);
    const gs_model *m = &s->m;
    for (size_t k = 0; k < 3 * (size_t)n; k++) {
        s->s.acc[k] = s->force[k] / m->mass;
        s->s.alpha[k] = s->torque[k] / m->inertia;
    }
    for (uint32_t i = 0; i < n; i++) s->s.acc[3 * i + 2] -= m->gravity;
    s->c.grain_steps_in_contact = s->c.grain_steps = 0;
    memset(s->c.contacts, 0, sizeof s->c.contacts);
    return GS_OK;
}

int gs_sim_step(gs_sim *s)
{
    const gs_model *m = &s->m;
    uint32_t n = s->s.n;
    double dt = m->dt, hdt2 = 0.5 * dt * dt, hdt = 0.5 * dt;
    double *x = s->s.pos, *v = s->s.vel, *w = s->s.omega, *a = s->s.acc, *al = s->s.alpha;
    /* move and predict */
    for (size_t k = 0; k < 3 * (size_t)n; k++) {
        x[k] += v[k] * dt + a[k] * hdt2;
        s->vstar[k] = v[k] + a[k] * dt;
    }
    if (m->any_friction)
        for (size_t k = 0; k < 3 * (size_t)n; k++) s->wstar[k] = w[k] + al[k] * dt;
    s->s.step++;
    forces(s, (double)s->s.step * dt);
    /* correct */
    double im = 1 / m->mass, iI = 1 / m->inertia;
    for (uint32_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) {
            size_t k = 3 * (size_t)i + c;
            double an = s->force[k] * im - (c == 2 ? m->gravity : 0);
            v[k] += (a[k] + an) * hdt;
            a[k] = an;
            if (m->any_friction) {
                double aln = s->torque[k] * iI;
                w[k] += (al[k] + aln) * hdt;
                al[k] = aln;
            }
            if (!isfinite(an) && !s->fail.code) s->fail = (gs_failure){GS_ENAN, s->s.step, i, i, -1, 0};
        }
    s->c.steps++;
    return s->fail.code;
}

double gs_sim_energy(gs_sim *s)
{
    const gs_model *m = &s->m;
    double e = 0;
    for (uint32_t i = 0; i < s->s.n; i++) {
        const double *v = &s->s.vel[3 * i], *w = &s->s.omega[3 * i];
        e += 0.5 * m->mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        e += 0.5 * m->inertia * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        e += m->mass * m->gravity * s->s.pos[3 * i + 2];
    }
    /* elastic energy of grain-grain overlaps (walls are still in energy tests) */
    for (uint32_t i = 0; i < s->s.n; i++)
        for (uint32_t j = i + 1; j < s->s.n; j++) {
            const double *x = s->s.pos;
            double d[3] = {x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]};
            d[0] -= m->L * nearbyint(d[0] / m->L);
            d[1] -= m->L * nearbyint(d[1] / m->L);
            double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if (r < m->sigma) e += 0.5 * m->kappa[GS_SPHERE] * (m->sigma - r) * (m->sigma - r);
        }
    double zf = gs_floor_z(m, (double)s->s.step * m->dt);
    for (uint32_t i = 0; i < s->s.n; i++) {
        double h = s->s.pos[3 * i + 2] - zf, hc = zf + m->gap - s->s.pos[3 * i + 2];
        if (h < m->radius) e += 0.5 * m->kappa[GS_FLOOR] * (m->radius - h) * (m->radius - h);
        if (hc < m->radius) e += 0.5 * m->kappa[GS_CEILING] * (m->radius - hc) * (m->radius - hc);
    }
    return e;
}

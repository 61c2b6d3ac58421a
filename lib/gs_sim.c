/* gs_sim.c -- the step of doc/model.md, read top to bottom as the algorithm:
 * move, predict, find contacts, sum forces, correct.
 *
 * Contact search skips what a scene does not need: scatterers are looked at
 * only by grains low enough to touch one, plates only by grains within a
 * radius of them, and friction and rotation cost nothing when every mu is
 * zero.  Candidates come from Verlet lists (gs_sim.h) built in O(N) from a
 * cell grid for grains and from a fixed grid of the scatterers, which do not
 * move in the floor's frame.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gs_contact.h"
#include "gs_sim.h"
#include "gs_step.h"

static void *xcalloc(size_t n, size_t size, int *bad)
{
    void *p = calloc(n ? n : 1, size);
    if (!p) *bad = 1;
    return p;
}

/* As xcalloc, starting on a cache line, for the per-grain records. */
static void *xcalloc_lines(size_t n, size_t size, int *bad)
{
    size_t bytes = ((n ? n : 1) * size + 63) / 64 * 64; /* aligned_alloc wants a multiple of the alignment */
    void *p = aligned_alloc(64, bytes);
    if (p) memset(p, 0, bytes);
    else *bad = 1;
    return p;
}

/* The grid cell of scatterer k. */
static size_t scat_cell(const gs_sim *s, uint32_t k)
{
    double L = s->m.L;
    int cx = gs_cell_of(s->s.sub[2 * k], L, s->scell, s->ns), cy = gs_cell_of(s->s.sub[2 * k + 1], L, s->scell, s->ns);
    return (size_t)cy * s->ns + cx;
}

int gs_sim_init(gs_sim *s)
{
    uint32_t n = s->s.n, nsub = s->s.nsub;
    int bad = 0;
    /* skins: see gs_sim.h */
    if (!(s->skin > 0)) s->skin = (s->jump ? GS_SKIN_JUMP : GS_SKIN_STEP) * s->m.sigma;
    if (!s->jump) s->skin_scat = s->skin;
    else if (!(s->skin_scat > 0)) s->skin_scat = GS_SKIN_SCAT_JUMP * s->m.sigma;
    s->wk = xcalloc_lines(n, sizeof *s->wk, &bad);
    /* one record a cache line (gs_sim.h) */
    _Static_assert(sizeof(gs_grain) == 64, "gs_grain is one cache line");
    s->g = xcalloc_lines(n, sizeof *s->g, &bad);
    s->eel = xcalloc(n, sizeof(double), &bad);
    s->cell_next = xcalloc(n, sizeof(uint32_t), &bad);
    s->cell_prev = xcalloc(n, sizeof(uint32_t), &bad);
    s->cell_of = xcalloc(n, sizeof(uint32_t), &bad);
    s->nb_added = xcalloc(n, sizeof(uint32_t), &bad);
    s->next_search = xcalloc(n, sizeof(uint64_t), &bad);
    s->tlist = xcalloc(n, sizeof(uint32_t), &bad);
    s->prev_tlist = xcalloc(n, sizeof(uint32_t), &bad);
    s->busy = xcalloc(n, sizeof(uint32_t), &bad);
    s->act = xcalloc(n, sizeof(uint32_t), &bad);
    s->heap = xcalloc(n, sizeof(uint32_t), &bad);
    s->hpos = xcalloc(n, sizeof(uint32_t), &bad);
    s->hkey = xcalloc(n, sizeof(uint64_t), &bad);
    s->view_pos = xcalloc(3 * (size_t)n, sizeof(double), &bad);
    s->view_vel = xcalloc(3 * (size_t)n, sizeof(double), &bad);
    s->view_omega = xcalloc(3 * (size_t)n, sizeof(double), &bad);
    s->all_busy = 1;
    /* Grain cells at least as wide as the list range sigma + skin; with
     * fewer than 3 per side the stencil would see a cell twice: all pairs. */
    double L = s->m.L;
    s->nc = (int)floor(L / (s->m.sigma + s->skin));
    if (s->nc < 3) s->nc = 0;
    s->cell = s->nc ? L / s->nc : L;
    s->cell_head = xcalloc(s->nc ? (size_t)s->nc * s->nc : 1, sizeof(uint32_t), &bad);
    /* Scatterer grid: cells at least the list range rc + skin. */
    s->ns = (int)floor(L / (s->m.rc_scat + s->skin_scat));
    if (s->ns < 3) s->ns = 1;
    s->scell = L / s->ns;
    size_t ncell = (size_t)s->ns * s->ns;
    s->sgrid_start = xcalloc(ncell + 1, sizeof(uint32_t), &bad);
    s->sgrid = xcalloc(nsub, sizeof *s->sgrid, &bad);
    s->drive_tab = xcalloc(2 * GS_DRIVE_BLOCK, sizeof(double), &bad);
    if (bad) return -1;
    gs_drive_init(s);
    /* counting sort of scatterers by cell (stable: index order within a cell) */
    uint32_t *count = calloc(ncell + 1, sizeof(uint32_t));
    if (!count) return -1;
    for (uint32_t k = 0; k < nsub; k++)
        count[scat_cell(s, k) + 1]++;
    for (size_t c = 0; c < ncell; c++) count[c + 1] += count[c];
    memcpy(s->sgrid_start, count, (ncell + 1) * sizeof(uint32_t));
    for (uint32_t k = 0; k < nsub; k++) {
        uint32_t q = count[scat_cell(s, k)]++;
        s->sgrid[q] = (gs_scat_entry){k, s->s.sub[2 * k], s->s.sub[2 * k + 1]};
    }
    free(count);
    s->scat_cap = 0;
    return 0;
}

void gs_sim_free(gs_sim *s)
{
    free(s->wk);
    free(s->g);
    free(s->eel);
    free(s->nb);
    free(s->nb_scratch);
    free(s->nb_added);
    free(s->scat);
    free(s->cell_head);
    free(s->cell_next);
    free(s->cell_prev);
    free(s->cell_of);
    free(s->next_search);
    free(s->tlist);
    free(s->prev_tlist);
    free(s->busy);
    free(s->act);
    free(s->heap);
    free(s->hpos);
    free(s->hkey);
    free(s->view_pos);
    free(s->view_vel);
    free(s->view_omega);
    free(s->sgrid_start);
    free(s->sgrid);
    free(s->cpair_key);
    free(s->drive_tab);
}

/* Record a contact for the counters and the overlap guard. */
static int note(gs_sim *s, int type, double xi, uint32_t i, uint32_t j)
{
    s->c.contacts[type]++;
    if (xi > s->c.max_overlap[type]) s->c.max_overlap[type] = xi;
    if (!s->g[i].touched) s->g[i].touched = 1, s->eel[i] = 0, s->tlist[s->ntouched++] = i;
    if (type == GS_SPHERE && !s->g[j].touched) s->g[j].touched = 1, s->eel[j] = 0, s->tlist[s->ntouched++] = j;
    if (s->jump) { /* what the jump integrator's energy bound needs (gs_freeflight.c) */
        if (type == GS_SPHERE) s->g[i].unbounded = s->g[j].unbounded = 1;
        else s->eel[i] += 0.5 * s->m.kappa[type] * xi * xi;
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
    gs_contact(m, GS_SPHERE, xi, nrm, vrel, F, T);
    for (int c = 0; c < 3; c++) {
        s->wk[i].force[c] += F[c];
        s->wk[j].force[c] -= F[c];
        s->wk[i].torque[c] += T[c];
        s->wk[j].torque[c] += T[c];
    }
    note(s, GS_SPHERE, xi, i, j);
}

/* A pair needs looking at only when neither grain is certified free. */
static void grain_pairs(gs_sim *s)
{
    uint64_t step = s->s.step;
    const uint64_t *ns = s->next_search;
    for (uint32_t i = 0; i < s->s.n; i++) {
        if (ns[i] > step) continue;
        const gs_pair_entry *list = s->nb + (size_t)i * s->nb_cap;
        for (uint32_t q = 0; q < s->g[i].nb_count; q++) /* each pair once, from its lower index */
            if (list[q].j > i && ns[list[q].j] <= step) gs_pair(s, i, &list[q]);
    }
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
        gs_contact(m, GS_FLOOR, R - h, n, vrel, F, T);
        note(s, GS_FLOOR, R - h, i, 0);
    }
    double hc = zf + m->gap - x[2];
    if (hc < R) {
        double n[3] = {0, 0, -1};
        double vrel[3] = {v[0] + Rp * w[1], v[1] - Rp * w[0], v[2] - vzf};
        gs_contact(m, GS_CEILING, R - hc, n, vrel, F, T);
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
        gs_contact(m, GS_SCATTERER, xi, n, vrel, F, T);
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

/* Forces and torques at the current step from positions s->s.b[].pos and predicted
 * velocities vstar, wstar. */
static void forces(gs_sim *s)
{
    uint32_t n = s->s.n;
    gs_touched_reset(s);
    double zf, vzf;
    gs_drive(s, s->s.step, &zf, &vzf);
    uint64_t step = s->s.step, searched = 0;
    for (uint32_t i = 0; i < n; i++)
        if (s->next_search[i] <= step) {
            gs_walls(s, i, zf, vzf);
            searched++;
        }
    s->c.grain_steps_searched += searched;
    grain_pairs(s);
    s->c.grain_steps_in_contact += s->ntouched;
    s->c.grain_steps += n;
    /* busy: touched now or at the previous step */
    s->nbusy = 0;
    for (uint32_t q = 0; q < s->ntouched; q++) s->g[s->busy[s->nbusy++] = s->tlist[q]].mark = 1;
    for (uint32_t q = 0; q < s->nprev; q++)
        if (!s->g[s->prev_tlist[q]].mark) s->g[s->busy[s->nbusy++] = s->prev_tlist[q]].mark = 1;
    for (uint32_t q = 0; q < s->nbusy; q++) s->g[s->busy[q]].mark = 0;
}

int gs_sim_prime(gs_sim *s)
{
    uint32_t n = s->s.n;
    if (gs_sim_build_lists(s)) return -1;
    for (uint32_t i = 0; i < n; i++) {
        memset(&s->wk[i], 0, sizeof s->wk[i]);
        memcpy(s->wk[i].vstar, s->s.b[i].vel, sizeof s->wk[i].vstar);
        memcpy(s->wk[i].wstar, s->s.w[i].omega, sizeof s->wk[i].wstar);
    }
    forces(s);
    const gs_model *m = &s->m;
    for (uint32_t i = 0; i < n; i++) {
        gs_work *w = &s->wk[i];
        for (int c = 0; c < 3; c++) {
            s->s.b[i].acc[c] = w->force[c] / m->mass;
            s->s.w[i].alpha[c] = w->torque[c] / m->inertia;
            w->force[c] = w->torque[c] = 0;
        }
        s->s.b[i].acc[2] -= m->gravity;
    }
    s->all_busy = 1;
    if (s->jump) { /* everyone awake */
        for (uint32_t i = 0; i < n; i++) s->g[i].wake = 0;
        gs_jump_restore(s);
    }
    s->c.grain_steps_in_contact = s->c.grain_steps = s->c.grain_steps_searched = 0;
    memset(s->c.contacts, 0, sizeof s->c.contacts);
    return GS_OK;
}

/* Move and predict (doc/model.md "Integration"): positions and predicted
 * velocities of every grain; predicted spins only where the spin
 * acceleration may be non-zero (the busy grains of the last step; elsewhere
 * w* = w already).  The restrict pointers live only inside these loops: the
 * force code reads the same arrays through the struct. */
static void move_predict(gs_sim *s)
{
    uint32_t n = s->s.n;
    double dt = s->m.dt, hdt2 = 0.5 * dt * dt;
    gs_body *restrict b = s->s.b;
    gs_work *restrict wk = s->wk;
    for (uint32_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) {
            b[i].pos[c] += b[i].vel[c] * dt + b[i].acc[c] * hdt2;
            wk[i].vstar[c] = b[i].vel[c] + b[i].acc[c] * dt;
        }
    if (s->m.any_friction) {
        uint32_t nb = s->all_busy ? n : s->nbusy;
        for (uint32_t q = 0; q < nb; q++) {
            uint32_t i = s->all_busy ? q : s->busy[q];
            const gs_spin *w = &s->s.w[i];
            for (int c = 0; c < 3; c++) wk[i].wstar[c] = w->omega[c] + w->alpha[c] * dt;
        }
    }
}

/* Correct.  A grain away from contacts this step and the last has zero
 * force and torque and a = (0, 0, -g), alpha = 0: of its update only
 * v_z += (-g - g) dt/2 changes anything (the same arithmetic as for every
 * grain, so the results are the same bits).  The busy grains get the whole
 * update, and their forces and torques are cleared for the next step. */
static void correct(gs_sim *s)
{
    const gs_model *m = &s->m;
    uint32_t n = s->s.n;
    double hdt = 0.5 * m->dt, im = 1 / m->mass, iI = 1 / m->inertia, g = m->gravity;
    { /* restrict only within this loop: gs_correct_one reaches the same arrays */
        const gs_work *restrict wk = s->wk;
        gs_body *restrict b = s->s.b;
        for (uint32_t i = 0; i < n; i++) {
            double *v = b[i].vel, *a = b[i].acc;
            double an = wk[i].force[2] * im - g;
            v[2] += (a[2] + an) * hdt;
            a[2] = an;
        }
    }
    int all = s->all_busy;
    uint32_t nb = all ? n : s->nbusy;
    for (uint32_t q = 0; q < nb; q++) gs_correct_one(s, all ? q : s->busy[q], hdt, im, iI, g, 0);
    gs_clear_touched_forces(s);
    s->all_busy = 0;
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

int gs_sim_step(gs_sim *s)
{
    if (s->jump) return gs_jump_step(s);
    move_predict(s);
    s->s.step++;
    if (gs_lists_stale(s) && gs_sim_build_lists(s)) {
        s->fail = (gs_failure){GS_ENOMEM, s->s.step, 0, 0, -1, 0};
        return s->fail.code;
    }
    forces(s);
    correct(s);
    gs_check_finite(s);
    if (s->skip) gs_freeflight_update(s);
    s->c.steps++;
    return s->fail.code;
}

void gs_sim_view(gs_sim *s, const double **pos, const double **vel, const double **omega)
{
    uint32_t n = s->s.n;
    for (uint32_t i = 0; i < n; i++) {
        gs_current(s, i, &s->view_pos[3 * (size_t)i], &s->view_vel[3 * (size_t)i]);
        memcpy(&s->view_omega[3 * (size_t)i], s->s.w[i].omega, sizeof s->s.w[i].omega);
    }
    *pos = s->view_pos;
    *vel = s->view_vel;
    if (omega) *omega = s->view_omega;
}

double gs_sim_energy(gs_sim *s)
{
    const gs_model *m = &s->m;
    const double *pos, *vel, *omega;
    gs_sim_view(s, &pos, &vel, &omega);
    double e = 0;
    for (uint32_t i = 0; i < s->s.n; i++) {
        const double *v = &vel[3 * i], *w = &omega[3 * i];
        e += 0.5 * m->mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        e += 0.5 * m->inertia * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        e += m->mass * m->gravity * pos[3 * i + 2];
    }
    /* elastic energy of grain-grain overlaps (walls are still in energy tests) */
    for (uint32_t i = 0; i < s->s.n; i++)
        for (uint32_t j = i + 1; j < s->s.n; j++) {
            const double *x = pos;
            double d[3] = {x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]};
            d[0] -= m->L * nearbyint(d[0] / m->L);
            d[1] -= m->L * nearbyint(d[1] / m->L);
            double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if (r < m->sigma) e += 0.5 * m->kappa[GS_SPHERE] * (m->sigma - r) * (m->sigma - r);
        }
    double zf = gs_floor_z(m, (double)s->s.step * m->dt);
    for (uint32_t i = 0; i < s->s.n; i++) {
        const double *x = &pos[3 * i];
        double h = x[2] - zf, hc = zf + m->gap - x[2];
        if (h < m->radius) e += 0.5 * m->kappa[GS_FLOOR] * (m->radius - h) * (m->radius - h);
        if (hc < m->radius) e += 0.5 * m->kappa[GS_CEILING] * (m->radius - hc) * (m->radius - hc);
        for (uint32_t k = 0; k < s->s.nsub; k++) {
            double dx = x[0] - s->s.sub[2 * k], dy = x[1] - s->s.sub[2 * k + 1];
            dx -= m->L * nearbyint(dx / m->L);
            dy -= m->L * nearbyint(dy / m->L);
            double r = sqrt(dx * dx + dy * dy + h * h);
            if (r < m->rc_scat) e += 0.5 * m->kappa[GS_SCATTERER] * (m->rc_scat - r) * (m->rc_scat - r);
        }
    }
    return e;
}

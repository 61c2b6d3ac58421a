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
#include "gs_sim.h"
#include "gs_step.h"

static void *calloc_or_flag(size_t n, size_t size, int *bad)
{
    void *p = calloc(n ? n : 1, size);
    if (!p) *bad = 1;
    return p;
}

/* As calloc_or_flag, starting on a cache line, for the per-grain records. */
static void *calloc_lines_or_flag(size_t n, size_t size, int *bad)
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
    if (!(s->skin > 0)) s->skin = (s->integrator == GS_JUMP ? GS_SKIN_JUMP : GS_SKIN_STEP) * s->m.sigma;
    if (s->integrator != GS_JUMP) s->skin_scat = s->skin;
    else if (!(s->skin_scat > 0)) s->skin_scat = GS_SKIN_SCAT_JUMP * s->m.sigma;
    s->wk = calloc_lines_or_flag(n, sizeof *s->wk, &bad);
    /* one record a cache line (gs_sim.h) */
    _Static_assert(sizeof(gs_grain) == 64, "gs_grain is one cache line");
    s->g = calloc_lines_or_flag(n, sizeof *s->g, &bad);
    s->eel = calloc_or_flag(n, sizeof(double), &bad);
    s->cell_next = calloc_or_flag(n, sizeof(uint32_t), &bad);
    s->cell_prev = calloc_or_flag(n, sizeof(uint32_t), &bad);
    s->cell_of = calloc_or_flag(n, sizeof(uint32_t), &bad);
    s->nb_added = calloc_or_flag(n, sizeof(uint32_t), &bad);
    s->next_search = calloc_or_flag(n, sizeof(uint64_t), &bad);
    s->tlist = calloc_or_flag(n, sizeof(uint32_t), &bad);
    s->prev_tlist = calloc_or_flag(n, sizeof(uint32_t), &bad);
    s->busy = calloc_or_flag(n, sizeof(uint32_t), &bad);
    s->act = calloc_or_flag(n, sizeof(uint32_t), &bad);
    s->heap = calloc_or_flag(n, sizeof(uint32_t), &bad);
    s->hpos = calloc_or_flag(n, sizeof(uint32_t), &bad);
    s->hkey = calloc_or_flag(n, sizeof(uint64_t), &bad);
    s->wall_free = calloc_or_flag(n, sizeof(uint64_t), &bad);
    s->view_pos = calloc_or_flag(3 * (size_t)n, sizeof(double), &bad);
    s->view_vel = calloc_or_flag(3 * (size_t)n, sizeof(double), &bad);
    s->view_omega = calloc_or_flag(3 * (size_t)n, sizeof(double), &bad);
    s->all_busy = 1;
    /* Grain cells at least as wide as the list range sigma + skin; with
     * fewer than 3 per side the stencil would see a cell twice: all pairs. */
    double L = s->m.L;
    s->nc = (int)floor(L / (s->m.sigma + s->skin));
    if (s->nc < 3) s->nc = 0;
    s->cell = s->nc ? L / s->nc : L;
    s->cell_head = calloc_or_flag(s->nc ? (size_t)s->nc * s->nc : 1, sizeof(uint32_t), &bad);
    /* Scatterer grid: cells at least the list range rc + skin. */
    s->ns = (int)floor(L / (s->m.rc_scat + s->skin_scat));
    if (s->ns < 3) s->ns = 1;
    s->scell = L / s->ns;
    size_t ncell = (size_t)s->ns * s->ns;
    s->sgrid_start = calloc_or_flag(ncell + 1, sizeof(uint32_t), &bad);
    s->sgrid = calloc_or_flag(nsub, sizeof *s->sgrid, &bad);
    s->drive_tab = calloc_or_flag(2 * GS_DRIVE_BLOCK, sizeof(double), &bad);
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
    free(s->wall_free);
    free(s->view_pos);
    free(s->view_vel);
    free(s->view_omega);
    free(s->sgrid_start);
    free(s->sgrid);
    free(s->cpair_key);
    free(s->drive_tab);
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
    gs_plain_forces(s);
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
    if (s->integrator == GS_JUMP) { /* everyone awake */
        for (uint32_t i = 0; i < n; i++) s->g[i].wake = 0;
        gs_jump_restore(s);
    }
    s->c.grain_steps_in_contact = s->c.grain_steps = s->c.grain_steps_searched = 0;
    memset(s->c.contacts, 0, sizeof s->c.contacts);
    return GS_OK;
}

int gs_sim_step(gs_sim *s)
{
    return s->integrator == GS_JUMP ? gs_jump_step(s) : gs_plain_step(s);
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


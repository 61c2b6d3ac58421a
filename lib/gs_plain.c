/* gs_plain.c -- the step integrators plain and skip: every grain moved,
 * predicted and corrected every step (doc/model.md "Integration"), contacts
 * searched for every grain (plain) or only for those not certified free
 * (skip: gs_freeflight.c; the same bits).  Read top to bottom as the
 * algorithm: move, predict, find contacts, sum forces, correct.  The jump
 * integrator (gs_jump.c) is its peer over the same force kernel
 * (gs_force.c).
 */
#include <math.h>
#include <string.h>

#include "gs_sim.h"
#include "gs_step.h"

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

/* Forces and torques at the current step from positions s->s.b[].pos and predicted
 * velocities vstar, wstar. */
void gs_plain_forces(gs_sim *s)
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
    for (uint32_t i = 0; i < n; i++) gs_verlet_move(&b[i], &wk[i], dt, hdt2);
    if (s->m.any_friction) {
        uint32_t nb = s->all_busy ? n : s->nbusy;
        for (uint32_t q = 0; q < nb; q++) {
            uint32_t i = s->all_busy ? q : s->busy[q];
            gs_verlet_spin(&s->s.w[i], &wk[i], dt);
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
        for (uint32_t i = 0; i < n; i++) gs_verlet_correct_z(&b[i], &wk[i], hdt, im, g);
    }
    int all = s->all_busy;
    uint32_t nb = all ? n : s->nbusy;
    for (uint32_t q = 0; q < nb; q++) gs_correct_one(s, all ? q : s->busy[q], hdt, im, iI, g, 0);
    gs_clear_touched_forces(s);
    s->all_busy = 0;
}

int gs_plain_step(gs_sim *s)
{
    move_predict(s);
    s->s.step++;
    if (gs_lists_stale(s) && gs_sim_build_lists(s)) {
        s->fail = (gs_failure){GS_ENOMEM, s->s.step, 0, 0, -1, 0};
        return s->fail.code;
    }
    gs_plain_forces(s);
    correct(s);
    gs_check_finite(s);
    if (s->integrator == GS_SKIP) gs_freeflight_update(s);
    s->c.steps++;
    return s->fail.code;
}


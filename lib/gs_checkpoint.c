/* gs_checkpoint.c -- the simulator's state as the bytes of a checkpoint,
 * and back (gs_sim.h, "Checkpoints").  The layouts are fixed: checkpoints
 * written by earlier versions resume, and a resumed run goes on bit for bit,
 * because everything a step depends on is saved (the state, the step, the
 * jump integrator's free flights and the refs its lists were built from),
 * and nothing that depends on the order of its internal queues.
 * Little-endian throughout, whatever the machine.
 */
#include <string.h>

#include "gs_sim.h"
#include "gs_step.h"

void gs_le_put_u64(unsigned char *p, const uint64_t *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        for (int b = 0; b < 8; b++) p[8 * i + b] = (unsigned char)(v[i] >> (8 * b));
}

void gs_le_get_u64(uint64_t *v, const unsigned char *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t u = 0;
        for (int b = 7; b >= 0; b--) u = (u << 8) | p[8 * i + b];
        v[i] = u;
    }
}

void gs_le_put_double(unsigned char *p, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t u;
        memcpy(&u, &v[i], 8);
        gs_le_put_u64(p + 8 * i, &u, 1);
    }
}

void gs_le_get_double(double *v, const unsigned char *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t u;
        gs_le_get_u64(&u, p + 8 * i, 1);
        memcpy(&v[i], &u, 8);
    }
}

/* ---- state: five arrays of 3 n doubles, pos, vel, omega, acc, alpha ------ */

static double *state_field(const gs_state *s, uint32_t i, int a)
{
    switch (a) {
    case 0: return s->b[i].pos;
    case 1: return s->b[i].vel;
    case 2: return s->w[i].omega;
    case 3: return s->b[i].acc;
    default: return s->w[i].alpha;
    }
}

size_t gs_state_bytes(uint32_t n) { return 5 * 3 * (size_t)n * 8; }

void gs_state_pack(const gs_state *s, unsigned char *p)
{
    size_t m = 3 * (size_t)s->n;
    for (int a = 0; a < 5; a++)
        for (uint32_t i = 0; i < s->n; i++) gs_le_put_double(p + ((size_t)a * m + 3 * (size_t)i) * 8, state_field(s, i, a), 3);
}

void gs_state_unpack(gs_state *s, const unsigned char *p)
{
    size_t m = 3 * (size_t)s->n;
    for (int a = 0; a < 5; a++)
        for (uint32_t i = 0; i < s->n; i++) gs_le_get_double(state_field(s, i, a), p + ((size_t)a * m + 3 * (size_t)i) * 8, 3);
}

/* ---- counters: steps, grain-steps, in contact, contacts[4], overlaps[4] --- */

void gs_counters_pack(const gs_counters *c, uint64_t v[GS_COUNTER_WORDS])
{
    v[0] = c->steps;
    v[1] = c->grain_steps;
    v[2] = c->grain_steps_in_contact;
    for (int k = 0; k < GS_NTYPES; k++) {
        v[3 + k] = c->contacts[k];
        memcpy(&v[3 + GS_NTYPES + k], &c->max_overlap[k], 8);
    }
}

void gs_counters_unpack(gs_counters *c, const uint64_t v[GS_COUNTER_WORDS])
{
    c->steps = v[0];
    c->grain_steps = v[1];
    c->grain_steps_in_contact = v[2];
    for (int k = 0; k < GS_NTYPES; k++) {
        c->contacts[k] = v[3 + k];
        memcpy(&c->max_overlap[k], &v[3 + GS_NTYPES + k], 8);
    }
}

/* ---- the jump integrator's free flights ------------------------------------
 * Who sleeps since when until when, where the lists were built, and which
 * certificates rely on free neighbours (the state holds the sleepers'
 * anchors): n u64 anchors, n u64 wake steps, 2 n doubles ref, 2 n doubles
 * sref, n relies bytes, n u64 wall_free steps.  A checkpoint of a version
 * without wall_free (49 n bytes) is read with none kept: the run goes on
 * correctly, though not bit for bit as the older version would have. */

#define GS_FLIGHT_OLD 49   /* bytes a grain before wall_free, which follows them */
#define GS_FLIGHT_BYTES 57
size_t gs_flight_bytes(const gs_sim *s) { return s->integrator == GS_JUMP ? (size_t)s->s.n * GS_FLIGHT_BYTES : 0; }

void gs_flight_pack(const gs_sim *s, unsigned char *p)
{
    size_t n = s->s.n;
    for (size_t i = 0; i < n; i++) {
        const gs_grain *g = &s->g[i];
        gs_le_put_u64(p + 8 * i, &g->anchor, 1);
        gs_le_put_u64(p + 8 * (n + i), &g->wake, 1);
        gs_le_put_double(p + 16 * (n + i), g->ref, 2);
        gs_le_put_double(p + 16 * (2 * n + i), g->sref, 2);
        p[48 * n + i] = g->relies;
        gs_le_put_u64(p + GS_FLIGHT_OLD * n + 8 * i, &s->wall_free[i], 1);
    }
}

int gs_sim_resume(gs_sim *s, const unsigned char *flight, size_t len)
{
    if (s->integrator != GS_JUMP) return gs_sim_build_lists(s) ? GS_ENOMEM : GS_OK;
    size_t n = s->s.n;
    int kept = len == n * GS_FLIGHT_BYTES;
    if (!flight || (!kept && len != n * GS_FLIGHT_OLD)) return GS_ECHECKPOINT;
    for (size_t i = 0; i < n; i++) {
        gs_grain *g = &s->g[i];
        gs_le_get_u64(&g->anchor, flight + 8 * i, 1);
        gs_le_get_u64(&g->wake, flight + 8 * (n + i), 1);
        gs_le_get_double(g->ref, flight + 16 * (n + i), 2);
        gs_le_get_double(g->sref, flight + 16 * (2 * n + i), 2);
        g->relies = flight[48 * n + i];
        s->wall_free[i] = 0;
        if (kept) gs_le_get_u64(&s->wall_free[i], flight + GS_FLIGHT_OLD * n + 8 * i, 1);
    }
    /* a sleeper wakes after the checkpoint's step and slept from before it */
    for (size_t i = 0; i < n; i++)
        if (s->g[i].wake && (s->g[i].wake <= s->s.step || s->g[i].anchor > s->s.step)) return GS_ECHECKPOINT;
    if (gs_sim_restore_lists(s)) return GS_ENOMEM;
    gs_jump_restore(s);
    return GS_OK;
}

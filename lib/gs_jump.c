/* gs_jump.c -- the jump integrator: grains in free flight are not stepped at
 * all, but advanced in closed form over the steps their certificate covers.
 *
 * Between contacts the step's recurrence (gs_sim.h) with a = (0, 0, -g) is
 * solved exactly by x0 + v0 tau - g tau^2 / 2 on the same time grid
 * (gs_flight), so a sleeping grain costs nothing per step: only the grains
 * in or near a contact (the awake ones) are moved, searched and corrected.
 * A grain goes to sleep when its certificate (gs_freeflight.c) promises at
 * least one free step, for as many steps as it promises, and no longer than
 * it takes to move skin/2 from where the lists were built (so the lists stay
 * valid without looking at it).  It is woken
 *   - when its certificate runs out: its state one step before is computed
 *     from the anchor, and the step moves and searches it as any grain;
 *   - when a neighbour has a grain-grain contact (nothing then bounds where
 *     it goes; likewise a plate contact under the centre law of plate
 *     friction, which can add energy), or any contact if the certificate counted on that
 *     neighbour's free flight (its relies flag): its state now is computed,
 *     its scatterer list refreshed if it moved too far, and it is searched
 *     from the next step on;
 *   - when an awake grain that strayed skin/2 from where its pair list was
 *     made gets a new one that lists it (its certificate did not know that
 *     grain): its state at the previous step is computed and it is moved and
 *     searched with the awake grains.
 * The result differs from the plain integrator's only by rounding: the
 * closed form rounds differently from step-by-step sums.  Everything here
 * depends only on the state, each grain's wake and anchor steps, relies
 * flag and the lists' refs (all checkpointed), never on the order of the
 * queue or of the awake list, so a resumed run gives the same bits.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gs_sim.h"
#include "gs_step.h"

/* ---- the queue of sleepers: a binary heap by wake step, indexed ---------- */

/* Place p of the heap holds grain heap[p] and its wake step hkey[p] (two
 * arrays indexed alike), so the sifting reads nothing of the grains;
 * hpos[i] is grain i's place */
static void heap_set(gs_sim *s, uint32_t p, uint32_t i, uint64_t key)
{
    s->heap[p] = i;
    s->hkey[p] = key;
    s->hpos[i] = p;
}

static void heap_up(gs_sim *s, uint32_t p)
{
    uint32_t i = s->heap[p];
    uint64_t key = s->hkey[p];
    while (p > 0) {
        uint32_t up = (p - 1) / 2;
        if (s->hkey[up] <= key) break;
        heap_set(s, p, s->heap[up], s->hkey[up]);
        p = up;
    }
    heap_set(s, p, i, key);
}

static void heap_down(gs_sim *s, uint32_t p)
{
    uint32_t i = s->heap[p], n = s->nheap;
    uint64_t key = s->hkey[p];
    for (;;) {
        uint32_t l = 2 * p + 1, m = l;
        if (l >= n) break;
        if (l + 1 < n && s->hkey[l + 1] < s->hkey[l]) m = l + 1;
        if (s->hkey[m] >= key) break;
        heap_set(s, p, s->heap[m], s->hkey[m]);
        p = m;
    }
    heap_set(s, p, i, key);
}

static void heap_push(gs_sim *s, uint32_t i)
{
    heap_set(s, s->nheap, i, s->g[i].wake);
    heap_up(s, s->nheap++);
}

static void heap_remove(gs_sim *s, uint32_t i)
{
    uint32_t p = s->hpos[i], last = --s->nheap;
    s->hpos[i] = UINT32_MAX;
    if (p == last) return;
    heap_set(s, p, s->heap[last], s->hkey[last]);
    uint32_t e = s->heap[p];
    heap_down(s, p);
    heap_up(s, s->hpos[e]);
}

/* ---- sleeping and waking -------------------------------------------------- */

/* Wake grain i with its state at step `step`. */
static void wake(gs_sim *s, uint32_t i, uint64_t step)
{
    double x[3], v[3];
    gs_flight(s, i, step, x, v);
    memcpy(s->s.b[i].pos, x, sizeof x);
    memcpy(s->s.b[i].vel, v, sizeof v);
    s->g[i].wake = 0;
    s->act[s->nact++] = i;
}

/* Wake sleeper i in the middle of a step (the awake grains have moved to
 * the new step): its state at the previous step, then the same move. */
static void wake_moved(gs_sim *s, uint32_t i)
{
    heap_remove(s, i);
    wake(s, i, s->s.step - 1);
    gs_predict_one(s, i);
}

/* A new pair list for awake grain i, which strayed skin/2 from its ref
 * (sleepers never do); the sleepers it gains as neighbours wake, appended to
 * the awake list.  The lists and the set woken depend only on the refs, not
 * on the order of the strays.  0, or -1 out of memory. */
static int refresh_stray(gs_sim *s, uint32_t i)
{
    int added = gs_pair_refresh(s, i);
    if (added < 0) return -1;
    for (int a = 0; a < added; a++)
        if (s->g[s->nb_added[a]].wake) wake_moved(s, s->nb_added[a]);
    return 0;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* Sort the step's contact keys (distinct).  A step has a few contacts (2-3
 * on the paper's scenes), where insertion sort costs a tenth of qsort's
 * call; a crowded step still gets qsort. */
static void sort_keys(uint64_t *key, size_t n)
{
    if (n > 32) {
        qsort(key, n, sizeof *key, cmp_u64);
        return;
    }
    for (size_t a = 1; a < n; a++) {
        uint64_t k = key[a];
        size_t p = a;
        while (p > 0 && key[p - 1] > k) key[p] = key[p - 1], p--;
        key[p] = k;
    }
}

/* The pairs of awake grains (a sleeper touches nothing), each once.  The
 * forces of those touching are summed in the order of the pair (lower
 * index, then higher: the lists are sorted), whatever the order of the
 * awake list: a fixed order. */
static int awake_pairs(gs_sim *s)
{
    const gs_body *b = s->s.b;
    double sg2 = s->m.sigma * s->m.sigma;
    size_t nc = 0;
    for (uint32_t q = 0; q < s->nact; q++) {
        uint32_t i = s->act[q];
        const gs_pair_entry *list = s->nb + (size_t)i * s->nb_cap;
        for (uint32_t p = 0; p < s->g[i].nb_count; p++) {
            const gs_pair_entry *e = &list[p];
            uint32_t j = e->j;
            if (j < i || s->g[j].wake) continue; /* each pair once; a sleeper touches nothing */
            const double *xi = b[i].pos, *xj = b[j].pos;
            double d0 = xi[0] - xj[0] - e->ox, d1 = xi[1] - xj[1] - e->oy;
            double d2 = xi[2] - xj[2];
            if (d0 * d0 + d1 * d1 + d2 * d2 >= sg2) continue;
            if (nc == s->cpair_cap) {
                size_t cap = 2 * nc + 64;
                uint64_t *k = realloc(s->cpair_key, cap * sizeof *k);
                if (!k) return -1;
                s->cpair_key = k;
                s->cpair_cap = cap;
            }
            s->cpair_key[nc++] = (uint64_t)i << 32 | p;
        }
    }
    uint64_t *key = s->cpair_key;
    sort_keys(key, nc);
    for (size_t c = 0; c < nc; c++) {
        uint32_t i = (uint32_t)(key[c] >> 32);
        gs_pair(s, i, s->nb + (size_t)i * s->nb_cap + (uint32_t)key[c]);
    }
    return 0;
}

/* Seconds until grain i (awake, moving freely) is skin/2 away, horizontally,
 * from where the lists were built: the root of |p + v t| = r. */
static double skin_time(const gs_sim *s, uint32_t i)
{
    const double *x = s->s.b[i].pos, *v = s->s.b[i].vel;
    double px = x[0] - s->g[i].ref[0], py = x[1] - s->g[i].ref[1];
    double r = 0.5 * s->skin * (1 - 1e-9);
    double vv = v[0] * v[0] + v[1] * v[1], pv = px * v[0] + py * v[1], c = px * px + py * py - r * r;
    if (c >= 0) return 0;
    if (vv == 0) return INFINITY;
    return (sqrt(pv * pv - vv * c) - pv) / vv; /* c < 0: one positive root */
}

/* Grain i's bound on meeting a plate or scatterer, in seconds, computed
 * now (gs_wall_free_time) and kept in wall_free as the last step it
 * certifies: t seconds certify the steps to floor(t/dt) - 1 from now
 * (certify). */
static double wall_time(gs_sim *s, uint32_t i, double zf, double vzf)
{
    double dt = s->m.dt, tw = gs_wall_free_time(s, i, zf, vzf), k = gs_floor(tw / dt) - 1;
    s->wall_free[i] = k >= 1 ? s->s.step + (uint64_t)gs_lo(k, 1e12) : 0;
    return tw;
}
/* The same bound from wall_free, while one computed earlier in this flight
 * (grain i untouched since) covers the next step: a bound on the flight's
 * path holds from any point of it (the path is the free-flight parabola,
 * asleep or stepped, up to the rounding the slack covers).  Seconds that
 * certify the steps to wall_free, or 0. */
static double wall_time_kept(const gs_sim *s, uint32_t i)
{
    uint64_t step = s->s.step, until = s->wall_free[i];
    return until > step + 1 ? (double)(until - step + 1) * s->m.dt : 0;
}

/* Seconds grain i (untouched this step) is certain to touch nothing, and
 * whether that relies on its neighbours' free flight: the wall bound kept
 * from earlier in the flight when another bound is the shorter (most
 * re-certifications: a neighbour cut the last one short), else a new one. */
static double certificate(gs_sim *s, uint32_t i, double zf, double vzf, int *relies)
{
    double ts = skin_time(s, i), tk = wall_time_kept(s, i);
    if (tk > 0) {
        double t = gs_lo(gs_jump_free_time(s, i, tk, vzf, relies), ts);
        if (t < tk) return t;
    }
    return gs_lo(gs_jump_free_time(s, i, wall_time(s, i, zf, vzf), vzf, relies), ts);
}

static int out_of_memory(gs_sim *s)
{
    if (!s->fail.code) s->fail = (gs_failure){GS_ENOMEM, s->s.step, 0, 0, -1, 0};
    return s->fail.code;
}

/* After a step: touched grains' sleeping neighbours wake; untouched awake
 * grains whose certificate covers a step or more go to sleep. */
static void certify(gs_sim *s, double zf, double vzf)
{
    uint64_t step = s->s.step;
    double dt = s->m.dt;
    uint32_t woken = s->nact; /* those woken below are appended from here */
    /* g[].mark: kept awake this step (touched, or next to a grain-grain
     * contact), cleared at the end */
    for (uint32_t t = 0; t < s->ntouched; t++) {
        uint32_t i = s->tlist[t];
        s->g[i].mark = 1;
        s->wall_free[i] = 0; /* a contact: a new flight */
        /* a grain-grain contact (or a centre-law plate contact) breaks
         * every bound on where i goes; any contact breaks the free flight
         * some certificates count on */
        int sph = s->g[i].unbounded;
        const gs_pair_entry *list = s->nb + (size_t)i * s->nb_cap;
        for (uint32_t q = 0; q < s->g[i].nb_count; q++) {
            uint32_t j = list[q].j;
            if (s->g[j].wake && (sph || s->g[j].relies)) {
                heap_remove(s, j);
                wake(s, j, step);
            }
            if (sph) s->g[j].mark = 1;
        }
    }
    /* a grain about to be certified that has come skin/4 from where its
     * pair list was made gets a new one, so that skin_time does not cut its
     * flight short; the sleepers the list gains wake, since their
     * certificates did not know it (and are certified in turn: the set is
     * the same in any order) */
    double lim = 0.0625 * s->skin * s->skin;
    for (uint32_t q = 0; q < s->nact; q++) {
        uint32_t i = s->act[q];
        if (s->g[i].mark || gs_moved2(s, i, s->g[i].ref) <= lim) continue;
        int added = gs_pair_refresh(s, i);
        if (added < 0) {
            out_of_memory(s);
            break;
        }
        for (int a = 0; a < added; a++) {
            uint32_t j = s->nb_added[a];
            if (!s->g[j].wake) continue;
            heap_remove(s, j);
            wake(s, j, step);
        }
    }
    /* a grain woken here may have slept farther than skin_scat/2 from where
     * its scatterer list was made: refresh it before it is certified */
    if (gs_scat_refresh_stale(s, s->act + woken, s->nact - woken)) out_of_memory(s);
    uint32_t na = 0;
    for (uint32_t q = 0; q < s->nact; q++) {
        uint32_t i = s->act[q];
        if (!s->g[i].mark) {
            int relies;
            double t = certificate(s, i, zf, vzf, &relies);
            double k = gs_floor(t / dt) - 1;
            if (k >= 1) {
                if (k > 1e12) k = 1e12;
                s->c.sleeps++;
                s->g[i].anchor = step;
                s->g[i].relies = (unsigned char)relies;
                s->g[i].wake = step + (uint64_t)k + 1; /* steps step+1 .. step+k are free */
                heap_push(s, i);
                continue;
            }
        }
        s->act[na++] = i;
    }
    for (uint32_t q = 0; q < na; q++) s->g[s->act[q]].mark = 0;
    s->nact = na;
}

/* Correct (doc/model.md "Integration") the awake grains, check them finite
 * (only a touched one can fail) and clear their forces for the next step
 * (only the awake can have any: a sleeper touches nothing), in one pass. */
static void correct_awake(gs_sim *s)
{
    const gs_model *m = &s->m;
    double hdt = 0.5 * m->dt, im = 1 / m->mass, iI = 1 / m->inertia;
    for (uint32_t q = 0; q < s->nact; q++) {
        uint32_t i = s->act[q];
        gs_correct_one(s, i, hdt, im, iI, m->gravity, 1);
        if (!gs_grain_finite(s, i) && !s->fail.code) s->fail = (gs_failure){GS_ENAN, s->s.step, i, i, -1, 0};
        double *f = s->wk[i].force, *t = s->wk[i].torque;
        f[0] = f[1] = f[2] = t[0] = t[1] = t[2] = 0;
    }
}

/* Start loading what waking grain i will read: its record, state and lists
 * (a hint: nothing changes).  In a large box they are far from the cache. */
static void prefetch_grain(const gs_sim *s, uint32_t i)
{
#ifdef __GNUC__
    __builtin_prefetch(&s->g[i]);
    __builtin_prefetch(&s->wk[i]);
    __builtin_prefetch(&s->wk[i].torque[2]);
    __builtin_prefetch(s->s.b[i].pos);
    __builtin_prefetch(&s->s.b[i].acc[2]);
    __builtin_prefetch(s->s.w[i].omega);
    __builtin_prefetch(&s->s.w[i].alpha[2]);
    const char *nb = (const char *)(s->nb + (size_t)i * s->nb_cap);
    for (uint32_t b = 0; b < s->g[i].nb_count * sizeof(gs_pair_entry); b += 64) __builtin_prefetch(nb + b);
    const char *sc = (const char *)(s->scat + (size_t)i * s->scat_cap);
    for (uint32_t b = 0; b < s->g[i].scat_count * sizeof(gs_scat_entry); b += 64) __builtin_prefetch(sc + b);
#else
    (void)s, (void)i;
#endif
}

/* Prefetch the sleepers under heap place p due by step `due`. */
static void prefetch_due(const gs_sim *s, uint32_t p, uint64_t due)
{
    while (p < s->nheap && s->hkey[p] <= due) {
        prefetch_grain(s, s->heap[p]);
        prefetch_due(s, 2 * p + 1, due);
        p = 2 * p + 2;
    }
}

int gs_jump_step(gs_sim *s)
{
    /* wake those whose next step may hold a contact, at their state now */
    while (s->nheap && s->hkey[0] <= s->s.step + 1) {
        uint32_t i = s->heap[0];
        heap_remove(s, i);
        wake(s, i, s->s.step);
        /* its scatterer list will be renewed in this step: the grid is far
         * from the cache in a large box */
        if (gs_scat_stale(s, i)) gs_scat_prefetch(s, i);
    }
    /* those due at the next step: their data has a step's time to arrive */
    prefetch_due(s, 0, s->s.step + 2);
    s->s.step++;
    double zf = 0, vzf = 0;
    if (s->nact) gs_drive(s, s->s.step, &zf, &vzf);
    gs_touched_reset(s);
    /* Each awake grain in one pass, while its state is in the cache: move
     * it, renew its lists if it strayed, search its plates and scatterers
     * (which touch no other grain).  Sleepers woken by a renewed list are
     * appended, already moved, and have not strayed. */
    uint32_t moved = s->nact;
    for (uint32_t q = 0; q < s->nact; q++) {
        uint32_t i = s->act[q];
        if (q < moved) {
            gs_predict_one(s, i);
            if (gs_pair_stale(s, i) && refresh_stray(s, i)) return out_of_memory(s);
        }
        if (gs_scat_stale(s, i) && gs_scat_refresh(s, i)) return out_of_memory(s);
        gs_walls(s, i, zf, vzf);
    }
    if (awake_pairs(s)) return out_of_memory(s);
    s->c.grain_steps_searched += s->nact;
    s->c.grain_steps_in_contact += s->ntouched;
    s->c.grain_steps += s->s.n;
    correct_awake(s);
    certify(s, zf, vzf);
    s->c.steps++;
    return s->fail.code;
}

void gs_jump_restore(gs_sim *s)
{
    s->nheap = s->nact = 0;
    for (uint32_t i = 0; i < s->s.n; i++) {
        s->hpos[i] = UINT32_MAX;
        if (s->g[i].wake) heap_push(s, i);
        else s->act[s->nact++] = i;
    }
}

/* gs_lists.c -- the neighbour lists: for each grain, the grains within
 * sigma + skin of it and the scatterers within rc + skin_scat, horizontally.
 *
 * Pair lists are a function of the saved positions ref alone: j is in i's
 * list, and i in j's, exactly when |ref_i - ref_j| < sigma + skin (nearest
 * image).  While every grain stays within skin/2 of its ref, an unlisted
 * pair is more than sigma apart.  The step integrators reset every ref at
 * once when some grain strays (a build); the jump integrator resets only the
 * stray grain's (gs_pair_refresh), so the sleepers go on sleeping and the
 * cost of keeping lists does not grow with the number of grains.  Each
 * grain's list is sorted by index, so forces are summed, and lists rebuilt
 * from a checkpoint's refs, in an order that does not depend on their
 * history.  A grid of cells as wide as the list range, over the refs, finds
 * the candidates.
 */
#include <stdlib.h>
#include <string.h>

#include "gs_sim.h"
#include "gs_step.h"

/* ---- the cell grid over ref ---------------------------------------------- */

static uint32_t ref_cell(const gs_sim *s, uint32_t i)
{
    int nc = s->nc;
    int cx = gs_cell_of(s->g[i].ref[0], s->m.L, s->cell, nc), cy = gs_cell_of(s->g[i].ref[1], s->m.L, s->cell, nc);
    return (uint32_t)(cy * nc + cx);
}

static void cell_insert(gs_sim *s, uint32_t i)
{
    uint32_t c = ref_cell(s, i), h = s->cell_head[c];
    s->cell_of[i] = c;
    s->cell_prev[i] = UINT32_MAX;
    s->cell_next[i] = h;
    if (h != UINT32_MAX) s->cell_prev[h] = i;
    s->cell_head[c] = i;
}

static void cell_remove(gs_sim *s, uint32_t i)
{
    uint32_t p = s->cell_prev[i], x = s->cell_next[i];
    if (p != UINT32_MAX) s->cell_next[p] = x;
    else s->cell_head[s->cell_of[i]] = x;
    if (x != UINT32_MAX) s->cell_prev[x] = p;
}

/* ---- pair lists ------------------------------------------------------------ */

/* j is listed for i: (i, j) and (j, i) give the same verdict and opposite
 * offsets, bit for bit (differences and round-half-even are odd). */
static int near_ref(const gs_sim *s, uint32_t i, uint32_t j, gs_pair_entry *e)
{
    const double *a = s->g[i].ref, *b = s->g[j].ref;
    double L = s->m.L, rl = s->m.sigma + s->skin;
    double dx = a[0] - b[0], dy = a[1] - b[1];
    double ox = L * gs_round(dx / L), oy = L * gs_round(dy / L);
    dx -= ox;
    dy -= oy;
    if (dx * dx + dy * dy >= rl * rl) return 0;
    *e = (gs_pair_entry){j, ox, oy};
    return 1;
}

/* The entries of now[0..n_now) not in old[0..n_old) (both sorted), into
 * out; their number. */
static uint32_t gained(const gs_pair_entry *old, uint32_t n_old, const gs_pair_entry *now, uint32_t n_now, uint32_t *out)
{
    uint32_t nadd = 0;
    for (uint32_t a = 0, b = 0; a < n_now; a++) {
        while (b < n_old && old[b].j < now[a].j) b++;
        if (!(b < n_old && old[b].j == now[a].j)) out[nadd++] = now[a].j;
    }
    return nadd;
}

/* Insert e into the sorted list of cnt entries (room for one more). */
static void insert_sorted(gs_pair_entry *list, uint32_t cnt, gs_pair_entry e)
{
    uint32_t p = cnt;
    while (p > 0 && list[p - 1].j > e.j) list[p] = list[p - 1], p--;
    list[p] = e;
}

/* Grain i's neighbours from the refs, sorted, into out (room for cap).
 * Their number, or cap + 1 when they do not fit. */
static uint32_t collect(const gs_sim *s, uint32_t i, gs_pair_entry *out, uint32_t cap)
{
    uint32_t cnt = 0, n = s->s.n;
    gs_pair_entry e;
    if (!s->nc) {
        for (uint32_t j = 0; j < n; j++)
            if (j != i && near_ref(s, i, j, &e)) {
                if (cnt == cap) return cap + 1;
                insert_sorted(out, cnt++, e);
            }
        return cnt;
    }
    int nc = s->nc;
    int cx = (int)(s->cell_of[i] % (uint32_t)nc), cy = (int)(s->cell_of[i] / (uint32_t)nc);
    for (int dy = -1; dy <= 1; dy++)
        for (int dx = -1; dx <= 1; dx++) {
            int gx = (cx + dx + nc) % nc, gy = (cy + dy + nc) % nc;
            for (uint32_t j = s->cell_head[gy * nc + gx]; j != UINT32_MAX; j = s->cell_next[j])
                if (j != i && near_ref(s, i, j, &e)) {
                    if (cnt == cap) return cap + 1;
                    insert_sorted(out, cnt++, e);
                }
        }
    return cnt;
}

/* Room for cap neighbours a grain (and the refresh's scratch lists, whose
 * first half is kept: a refresh that outgrows the room still needs the old
 * list it saved there). */
static int alloc_pairs(gs_sim *s, uint32_t cap)
{
    size_t n = s->s.n ? s->s.n : 1;
    gs_pair_entry *nb = malloc(n * cap * sizeof *nb), *scratch = malloc(2 * (size_t)cap * sizeof *scratch);
    if (!nb || !scratch) {
        free(nb);
        free(scratch);
        return -1;
    }
    if (s->nb_scratch) memcpy(scratch, s->nb_scratch, s->nb_cap * sizeof *scratch);
    free(s->nb);
    free(s->nb_scratch);
    s->nb = nb;
    s->nb_scratch = scratch;
    s->nb_cap = cap;
    return 0;
}

/* Every pair list from the refs, growing the storage until they fit. */
static int build_pairs(gs_sim *s)
{
    uint32_t n = s->s.n;
    if (s->nc) {
        for (int c = 0; c < s->nc * s->nc; c++) s->cell_head[c] = UINT32_MAX;
        for (uint32_t i = 0; i < n; i++) cell_insert(s, i);
    }
    /* small to begin with (most grains of a gas have one or two): the
     * dense scene of tests/physics_jump.c then outgrows it in a refresh */
    if (!s->nb_cap && alloc_pairs(s, 4)) return -1;
    for (;;) {
        uint32_t i = 0;
        for (; i < n; i++) {
            uint32_t cnt = collect(s, i, s->nb + (size_t)i * s->nb_cap, s->nb_cap);
            if (cnt > s->nb_cap) break;
            s->g[i].nb_count = cnt;
        }
        if (i == n) return 0;
        if (s->nb_cap > UINT32_MAX / 4 || alloc_pairs(s, 2 * s->nb_cap)) return -1;
    }
}

static void remove_entry(gs_sim *s, uint32_t j, uint32_t i)
{
    gs_pair_entry *list = s->nb + (size_t)j * s->nb_cap;
    uint32_t cnt = s->g[j].nb_count, p = 0;
    while (p < cnt && list[p].j != i) p++;
    if (p == cnt) return;
    memmove(list + p, list + p + 1, (cnt - p - 1) * sizeof *list);
    s->g[j].nb_count = cnt - 1;
}

int gs_pair_refresh(gs_sim *s, uint32_t i)
{
    uint32_t cap = s->nb_cap, n_old = s->g[i].nb_count;
    gs_pair_entry *old = s->nb_scratch, *now = s->nb_scratch + cap;
    memcpy(old, s->nb + (size_t)i * cap, n_old * sizeof *old);
    s->g[i].ref[0] = s->s.b[i].pos[0];
    s->g[i].ref[1] = s->s.b[i].pos[1];
    if (s->nc) {
        cell_remove(s, i);
        cell_insert(s, i);
    }
    uint32_t n_now = collect(s, i, now, cap), nadd = 0;
    int fits = n_now <= cap;
    if (fits) nadd = gained(old, n_old, now, n_now, s->nb_added);
    /* a neighbour gained needs room for i too */
    for (uint32_t a = 0; a < nadd && fits; a++) fits = s->g[s->nb_added[a]].nb_count < cap;
    s->pair_refreshes++;
    if (!fits) { /* a list would overflow: all of them again, with room */
        if (build_pairs(s)) return -1;
        old = s->nb_scratch; /* moved, with its contents */
        return (int)gained(old, n_old, s->nb + (size_t)i * s->nb_cap, s->g[i].nb_count, s->nb_added);
    }
    for (uint32_t b = 0; b < n_old; b++) remove_entry(s, old[b].j, i);
    for (uint32_t a = 0; a < n_now; a++) {
        uint32_t j = now[a].j;
        insert_sorted(s->nb + (size_t)j * cap, s->g[j].nb_count++, (gs_pair_entry){i, -now[a].ox, -now[a].oy});
    }
    memcpy(s->nb + (size_t)i * cap, now, n_now * sizeof *now);
    s->g[i].nb_count = n_now;
    return (int)nadd;
}

/* ---- scatterer lists -------------------------------------------------------- */

/* Scatterers within rc + skin_scat of grain i's sref, horizontally.
 * 1: list full. */
static int build_scat_one(gs_sim *s, uint32_t i)
{
    const gs_model *m = &s->m;
    double L = m->L, rl = m->rc_scat + s->skin_scat;
    double xi = s->g[i].sref[0], yi = s->g[i].sref[1];
    int ns = s->ns;
    int cx = gs_cell_of(xi, L, s->scell, ns), cy = gs_cell_of(yi, L, s->scell, ns);
    int span = ns >= 3 ? 1 : 0;
    gs_scat_entry *list = s->scat + (size_t)i * s->scat_cap;
    uint32_t cnt = 0;
    for (int dy = -span; dy <= span; dy++) {
        size_t row = (size_t)((cy + dy + ns) % ns) * ns;
        /* the cells of a row are one run in the grid unless it wraps */
        int wraps = cx - span < 0 || cx + span >= ns;
        for (int dx = -span; dx <= span; dx += wraps ? 1 : 2 * span + 1) {
            size_t g0 = row + (size_t)((cx + dx + ns) % ns), g1 = wraps ? g0 + 1 : g0 + 2 * span + 1;
            for (uint32_t q = s->sgrid_start[g0]; q < s->sgrid_start[g1]; q++) {
                const gs_scat_entry *c = &s->sgrid[q];
                /* the image nearest the grain, computed from (k, image) alone
                 * so that every build gives the same bits */
                double X = c->x + L * gs_round((xi - c->x) / L), Y = c->y + L * gs_round((yi - c->y) / L);
                double ddx = xi - X, ddy = yi - Y;
                if (ddx * ddx + ddy * ddy >= rl * rl) continue;
                if (cnt == s->scat_cap) return 1;
                list[cnt++] = (gs_scat_entry){c->k, X, Y};
            }
        }
    }
    /* by index, so that forces are summed in a fixed order (insertion:
     * lists are short) */
    for (uint32_t q = 1; q < cnt; q++) {
        gs_scat_entry e = list[q];
        uint32_t p = q;
        while (p > 0 && list[p - 1].k > e.k) list[p] = list[p - 1], p--;
        list[p] = e;
    }
    s->g[i].scat_count = cnt;
    return 0;
}

void gs_scat_prefetch(const gs_sim *s, uint32_t i)
{
#ifdef __GNUC__
    double L = s->m.L;
    int ns = s->ns;
    if (!s->s.nsub || ns < 3) return;
    int cx = gs_cell_of(s->s.b[i].pos[0], L, s->scell, ns), cy = gs_cell_of(s->s.b[i].pos[1], L, s->scell, ns);
    for (int dy = -1; dy <= 1; dy++) {
        size_t g = (size_t)((cy + dy + ns) % ns) * ns + (size_t)((cx - 1 + ns) % ns);
        const char *p = (const char *)&s->sgrid[s->sgrid_start[g]];
        for (int line = 0; line < 3; line++) __builtin_prefetch(p + 64 * line);
    }
#else
    (void)s, (void)i;
#endif
}

/* Every scatterer list, from sref, growing the storage until they fit. */
static int build_scat_all(gs_sim *s)
{
    uint32_t n = s->s.n;
    if (!s->s.nsub) return 0;
    for (;;) {
        if (!s->scat_cap) {
            s->scat_cap = 16;
            s->scat = malloc((size_t)n * s->scat_cap * sizeof *s->scat + 1);
            if (!s->scat) return -1;
        }
        int full = 0;
        for (uint32_t i = 0; i < n && !full; i++) full = build_scat_one(s, i);
        if (!full) return 0;
        /* storage that can overflow grows and retries */
        s->scat_cap *= 2;
        free(s->scat);
        s->scat = malloc((size_t)n * s->scat_cap * sizeof *s->scat + 1);
        if (!s->scat) return -1;
    }
}

int gs_scat_refresh(gs_sim *s, uint32_t i)
{
    s->g[i].sref[0] = s->s.b[i].pos[0];
    s->g[i].sref[1] = s->s.b[i].pos[1];
    s->scat_refreshes++;
    return build_scat_one(s, i) && build_scat_all(s) ? -1 : 0;
}

int gs_scat_refresh_stale(gs_sim *s, const uint32_t *list, uint32_t n)
{
    for (uint32_t q = 0; q < n; q++)
        if (gs_scat_stale(s, list[q]) && gs_scat_refresh(s, list[q])) return -1;
    return 0;
}

/* ---- building, and knowing when -------------------------------------------- */

int gs_sim_restore_lists(gs_sim *s)
{
    return build_pairs(s) || build_scat_all(s) ? -1 : 0;
}

int gs_sim_build_lists(gs_sim *s)
{
    uint32_t n = s->s.n;
    for (uint32_t i = 0; i < n; i++) {
        s->g[i].ref[0] = s->g[i].sref[0] = s->s.b[i].pos[0];
        s->g[i].ref[1] = s->g[i].sref[1] = s->s.b[i].pos[1];
    }
    if (gs_sim_restore_lists(s)) return -1;
    /* new lists: every certificate was made against the old ones */
    memset(s->next_search, 0, n * sizeof(uint64_t));
    s->rebuilds++;
    return 0;
}

int gs_lists_stale(const gs_sim *s)
{
    for (uint32_t i = 0; i < s->s.n; i++)
        if (gs_pair_stale(s, i)) return 1;
    return 0;
}

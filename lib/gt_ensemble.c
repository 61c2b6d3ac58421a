/* gt_ensemble.c -- which realisations belong in one ensemble, and the header
 * that says what a combined table was made of.
 *
 * An ensemble averages realisations of one physical system: msd, vdf and
 * rdf --ensemble, and fitdiff given several tables, report one D, T_g or
 * g(r) for it, with an error from the spread between realisations.  A glob
 * that catches another sweep point would give a plausible wrong number, so
 * every scene parameter must agree between realisations except those that
 * only say which realisation it is or how it was stored:
 *  - seed, substrate, substrate-seed, init, rng: another draw of the same
 *    system (that is what a realisation is);
 *  - time: the recorded length (each tool uses what it can: msd the lags
 *    common to all, vdf and rdf every frame of each);
 *  - integrator: jump and skip give the same statistics as plain (the same
 *    bits for skip, equal up to rounding for jump: gransim(1));
 *  - encoding, quantum-*, key-interval, level, fields: storage; the default
 *    quanta change D, T_g and g(r) by less than 1e-5 relative (gframe(5)),
 *    far below any ensemble's error, and a missing field is refused by the
 *    tool that needs it;
 *  - max-overlap: a safety stop of the run, not a parameter of the model;
 *  - every-steps: how frames are named (gframe(5)); the frame interval
 *    itself (every) must agree, and msd checks the stored spacing too;
 *  - source: where a packed stream came from (gframe pack).
 * Everything else, known or not, is physics: a key the suite does not know
 * (a packed stream's own) must agree too.  --mixed allows a difference, and
 * the header then says which keys differ and every value.
 */
#include <stdlib.h>
#include <string.h>

#include "gtool.h"

static const char *const may_differ[] = {
    "seed", "substrate", "substrate-seed", "init", "rng", "time", "integrator", "encoding", "quantum-pos",
    "quantum-vel", "quantum-omega", "key-interval", "level", "fields", "max-overlap", "every-steps", "source", NULL};

int gt_scene_key_may_differ(const char *key)
{
    for (const char *const *k = may_differ; *k; k++)
        if (!strcmp(*k, key)) return 1;
    return 0;
}

static char *group_label(const gt_group *g)
{
    size_t len = 1;
    for (int k = 0; k < g->n; k++) len += strlen(g->paths[k]) + 1;
    char *s = malloc(len + 8);
    if (!s) gt_die("out of memory");
    s[0] = 0;
    for (int k = 0; k < g->n; k++) {
        if (k) strcat(s, ",");
        strcat(s, strcmp(g->paths[k], "-") ? g->paths[k] : "(stdin)");
    }
    return s;
}

void gt_ensemble_init(gt_ensemble *e, const gt_group *groups, int n, int mixed)
{
    memset(e, 0, sizeof *e);
    e->n = n;
    e->groups = groups;
    e->mixed = mixed;
    e->scene = calloc((size_t)n, sizeof *e->scene);
    e->label = calloc((size_t)n, sizeof *e->label);
    if (!e->scene || !e->label) gt_die("out of memory");
    for (int k = 0; groups && k < n; k++) e->label[k] = group_label(&groups[k]);
}

void gt_ensemble_labels(gt_ensemble *e, const char *const *labels)
{
    for (int k = 0; k < e->n; k++) {
        free(e->label[k]);
        if (!(e->label[k] = strdup(labels[k]))) gt_die("out of memory");
    }
}

/* The first key (in a's order, then b's) whose values differ and may not. */
static const char *physics_differs(const gf_scene *a, const gf_scene *b)
{
    for (int pass = 0; pass < 2; pass++) {
        const gf_scene *x = pass ? b : a, *y = pass ? a : b;
        for (size_t i = 0; i < gf_scene_count(x); i++) {
            const char *key = gf_scene_key(x, i);
            if (gt_scene_key_may_differ(key)) continue;
            const char *v = gf_scene_get(y, key);
            if (!v || strcmp(v, gf_scene_value(x, i))) return key;
        }
    }
    return NULL;
}

static const char *shown(const gf_scene *s, const char *key)
{
    const char *v = gf_scene_get(s, key);
    return v ? v : "(absent)";
}

void gt_ensemble_add(gt_ensemble *e, int k, const gf_scene *scene)
{
    if (k < 0 || k >= e->n) return;
    if (!e->scene[k] && !(e->scene[k] = gf_scene_dup(scene))) gt_die("out of memory");
    /* against the first realisation seen, so the message names two files */
    int ref = -1;
    for (int j = 0; j < e->n; j++)
        if (j != k && e->scene[j]) {
            ref = j;
            break;
        }
    if (ref < 0) return;
    const char *key = physics_differs(e->scene[ref], e->scene[k]);
    if (!key) return;
    int a = ref < k ? ref : k, b = ref < k ? k : ref;
    if (!e->mixed)
        gt_die("realisations differ in scene parameter '%s': %s in %s, %s in %s (an ensemble shares its physics; "
               "--mixed combines them anyway, recorded in the header)",
               key, shown(e->scene[a], key), e->label[a], shown(e->scene[b], key), e->label[b]);
    if (!e->warned) {
        gt_warn("warning: --mixed: realisations differ in scene parameter '%s' (%s in %s, %s in %s): the header lists "
                "every value",
                key, shown(e->scene[a], key), e->label[a], shown(e->scene[b], key), e->label[b]);
        e->warned = 1;
    }
}

void gt_ensemble_open(gt_ensemble *e)
{
    for (int k = 0; k < e->n; k++) {
        const gt_group *g = &e->groups[k];
        int piped = 0;
        for (int i = 0; i < g->n; i++) piped |= !strcmp(g->paths[i], "-");
        if (piped || e->scene[k]) continue; /* stdin is read once: its scene comes with the tool's reading */
        gf_reader *r = gt_open_inputs(g->paths, g->n);
        gt_ensemble_add(e, k, gf_reader_scene(r));
        gf_reader_close(r);
    }
}

void gt_ensemble_free(gt_ensemble *e)
{
    for (int k = 0; k < e->n; k++) {
        gf_scene_free(e->scene[k]);
        free(e->label[k]);
    }
    free(e->scene);
    free(e->label);
    memset(e, 0, sizeof *e);
}

/* 1 when key has one value (or is absent) in every realisation's scene. */
static int shared(const gt_ensemble *e, const char *key)
{
    const char *v0 = NULL;
    int have0 = 0;
    for (int k = 0; k < e->n; k++) {
        if (!e->scene[k]) continue;
        const char *v = gf_scene_get(e->scene[k], key);
        if (!have0) {
            v0 = v;
            have0 = 1;
        } else if ((v == NULL) != (v0 == NULL) || (v && strcmp(v, v0))) {
            return 0;
        }
    }
    return 1;
}

/* Every key of every scene once, in the order first seen: as '# scene:'
 * lines, or (physics_only) the physical keys that differ, listed on f
 * when f is not NULL and counted. */
static void each_key(const gt_ensemble *e, FILE *f, int physics_only, int *count)
{
    for (int k = 0; k < e->n; k++) {
        if (!e->scene[k]) continue;
        for (size_t i = 0; i < gf_scene_count(e->scene[k]); i++) {
            const char *key = gf_scene_key(e->scene[k], i);
            int earlier = 0;
            for (int j = 0; j < k && !earlier; j++) earlier = e->scene[j] && gf_scene_get(e->scene[j], key);
            if (earlier) continue;
            if (physics_only) {
                if (!gt_scene_key_may_differ(key) && !shared(e, key)) {
                    if (f) fprintf(f, "%s%s", *count ? ", " : "", key);
                    ++*count;
                }
                continue;
            }
            if (shared(e, key)) {
                fprintf(f, "# scene: %s = %s\n", key, gf_scene_value(e->scene[k], i));
                continue;
            }
            fprintf(f, "# scene: %s = by realisation:", key);
            for (int j = 0; j < e->n; j++)
                fprintf(f, "%s %s", j ? "," : "", e->scene[j] ? shown(e->scene[j], key) : "(unread)");
            fputc('\n', f);
        }
    }
}

void gt_ensemble_header(FILE *f, int argc, char **argv, const gt_ensemble *e, const char *columns)
{
    fprintf(f, "# %s (granular %s)\n# command:", gt_prog(), GT_VERSION);
    for (int i = 0; i < argc; i++) fprintf(f, " %s", argv[i]);
    fputc('\n', f);
    for (int k = 0; k < e->n; k++) {
        const gf_scene *s = e->scene[k];
        if (e->n > 1) fprintf(f, "# input realisation: %s", e->label[k]);
        else {
            fprintf(f, "# input:");
            if (e->groups)
                for (int i = 0; i < e->groups[0].n; i++) fprintf(f, " %s", e->groups[0].paths[i]);
            else
                fprintf(f, " %s", e->label[0]);
        }
        /* what makes it this realisation: its seed and its floor */
        const char *sep = " (";
        if (e->n > 1) fprintf(f, "%srealisation %d", sep, k + 1), sep = ", ";
        if (s && gf_scene_get(s, "seed")) fprintf(f, "%sseed %s", sep, gf_scene_get(s, "seed")), sep = ", ";
        if (s && gf_scene_get(s, "substrate")) {
            fprintf(f, "%ssubstrate %s", sep, gf_scene_get(s, "substrate")), sep = ", ";
            if (gf_scene_get(s, "substrate-seed")) fprintf(f, " of seed %s", gf_scene_get(s, "substrate-seed"));
        } else if (s && gf_scene_get(s, "n-scatterers")) {
            fprintf(f, "%ssubstrate none: a flat floor", sep), sep = ", ";
        }
        if (s && gf_scene_get(s, "source")) fprintf(f, "%ssource %s", sep, gf_scene_get(s, "source")), sep = ", ";
        fputs(*sep == ',' ? ")\n" : "\n", f);
    }
    int differ = 0;
    each_key(e, NULL, 1, &differ);
    if (differ) {
        fprintf(f, "# mixed: --mixed combined realisations whose physical parameters differ: ");
        differ = 0;
        each_key(e, f, 1, &differ);
        fputc('\n', f);
    }
    int none = 0;
    each_key(e, f, 0, &none);
    for (int k = 0; k < e->n; k++) {
        if (!e->scene[k]) continue;
        for (size_t i = 0; i < gf_scene_history_count(e->scene[k]); i++) {
            if (k == 0) fprintf(f, "# history: %s\n", gf_scene_history(e->scene[k], i));
            else fprintf(f, "# history of realisation %d: %s\n", k + 1, gf_scene_history(e->scene[k], i));
        }
    }
    fprintf(f, "# columns: %s\n", columns);
}

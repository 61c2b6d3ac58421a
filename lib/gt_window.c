/* gt_window.c -- what the tools that read trajectories share: the time
 * window, realisations for ensembles, and the header of text tables. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gtool.h"

static int has_param(const gt_opts *o, const char *key)
{
    for (const gt_param *p = o->tool->params; p->key; p++)
        if (!strcmp(p->key, key)) return 1;
    return 0;
}

void gt_window_init(gt_window *w, const gt_opts *o)
{
    memset(w, 0, sizeof *w);
    w->have_from = gt_str(o, "from") != NULL;
    w->have_to = gt_str(o, "to") != NULL;
    w->from = w->have_from ? gt_num(o, "from", -INFINITY, INFINITY) : -INFINITY;
    w->to = w->have_to ? gt_num(o, "to", -INFINITY, INFINITY) : INFINITY;
    w->every = has_param(o, "every") ? gt_int(o, "every", 1, 1000000000) : 1;
    if (w->from > w->to) gt_usage("--from %g is after --to %g", w->from, w->to);
}

/* How frames are named, from the stream's scene: libgframe's rule
 * (gf_frame_name, gframe(5) FRAME NAMES), the time the run asked for a
 * frame, transient + k every, from which its stored time drifts by up to
 * k dt/2.  A bound takes a frame whose named time is within half a step of
 * it, or whose stored time is the bound as printed (below); without dt in
 * the scene, the stored time within 1e-9 relative (the rounding of printed
 * decimals). */
static void naming_init(gt_window *w, const gf_scene *sc)
{
    int rc = gf_naming_from_scene(&w->naming, sc);
    if (rc == GF_EFORMAT)
        gt_die("scene key every-steps = '%s' is not a whole number of steps >= 1", gf_scene_get(sc, "every-steps"));
    w->half_step = w->naming.dt / 2;
    w->named = w->naming.named;
    if (!w->named) return;
    w->transient = w->naming.origin;
    w->interval = w->naming.every;
    w->first_step = w->naming.origin_step;
    w->every_steps = w->naming.every_steps;
    /* how far a stored time may lie from its named one, per frame */
    w->drift = w->naming.drift * (double)w->every_steps;
}

/* The time frame f is known by (its named time). */
static double named_time(const gt_window *w, const gf_frame *f) { return gf_frame_name(&w->naming, f->step, f->time); }

static double slack(const gt_window *w, double t) { return fmax(w->half_step, 1e-9 * fmax(1, fabs(t))); }
/* the rounding of a printed decimal: a stored time as gframe dump prints it */
static double printed(double t) { return 1e-9 * fmax(1, fabs(t)); }

/* A bound takes a frame when its named time lies within the slack of it, or
 * its stored time matches it as printed: "--to 4" takes the frame the run
 * calls 4 s, and "--to 3.99986" (the time gframe dump prints for it) takes
 * it too.  Named and stored times grow together, so each test is monotone. */
static int before_from(const gt_window *w, const gf_frame *f)
{
    return named_time(w, f) < w->from - slack(w, w->from) && f->time < w->from - printed(w->from);
}
static int after_to(const gt_window *w, const gf_frame *f)
{
    return named_time(w, f) > w->to + slack(w, w->to) && f->time > w->to + printed(w->to);
}

int gt_window_next(gf_reader *r, gt_window *w, gf_frame *f)
{
    if (!w->started) {
        w->started = 1;
        naming_init(w, gf_reader_scene(r));
        if (w->have_from) {
            /* stored times may lie before the named ones: seek early enough
             * for the first frame named --from, then select by name */
            double early = slack(w, w->from);
            if (w->named) early += w->drift * (fmax(0, (w->from - w->transient) / w->interval) + 1);
            int rc = gf_reader_seek_time(r, w->from - early);
            if (rc) return rc;
        }
    }
    for (;;) {
        int rc = gf_reader_next_frame(r, f);
        if (rc) return rc;
        if (before_from(w, f)) continue;
        if (after_to(w, f)) {
            /* past the window: read on without decoding, so that damage
             * further on is still reported, but as a warning only: the
             * frames of the window are whole */
            gf_reader_want(r, 0);
            gf_frame g;
            while ((rc = gf_reader_next_frame(r, &g)) == GF_OK) {}
            if (rc != GF_END) {
                gt_warn_reader(r, rc);
                gt_warn("warning: the damage lies after the window (a frame after --to %g s was read whole before "
                        "it): the frames used are intact", w->to);
            }
            return GF_END;
        }
        if (w->seen++ % w->every == 0) return GF_OK;
    }
}

static const char *const field_values[GF_NFIELDS] = {"positions", "velocities", "angular velocities"};
static const char *const field_value[GF_NFIELDS] = {"position", "velocity", "angular velocity"};

/* Exit 1 with "PROG: FILE: record R at byte B: frame at t = T s (step S)WHAT". */
void gt_die_frame(gf_reader *r, const gf_frame *f, const char *what)
{
    const char *file = "?";
    uint64_t rec = 0, off = 0;
    gf_reader_where(r, &file, &rec, &off);
    gt_die("%s: record %llu at byte %llu: frame at t = %.9g s (step %llu)%s", file, (unsigned long long)rec,
           (unsigned long long)off, f->time, (unsigned long long)f->step, what);
}

void gt_frame_need(gf_reader *r, const gf_frame *f, unsigned fields)
{
    for (int k = 0; k < GF_NFIELDS; k++)
        if ((fields & GF_FIELD_BIT(k)) && !(f->fields & GF_FIELD_BIT(k))) {
            char what[64];
            snprintf(what, sizeof what, " has no %s", field_values[k]);
            gt_die_frame(r, f, what);
        }
}

/* Exit naming the first grain whose value of field k is not finite, or,
 * with bound, lies beyond it in a coordinate. */
static void check_values(gf_reader *r, const gf_frame *f, int k, double bound)
{
    const double *v = f->data[k];
    for (size_t i = 0; i < f->n; i++) {
        const double *g = v + 3 * i;
        if (fabs(g[0]) <= bound && fabs(g[1]) <= bound && fabs(g[2]) <= bound) continue; /* false for NaN */
        char what[256];
        if (!isfinite(g[0]) || !isfinite(g[1]) || !isfinite(g[2])) {
            snprintf(what, sizeof what, ": grain %zu's %s is not finite (%.17g, %.17g, %.17g)", i, field_value[k], g[0],
                     g[1], g[2]);
        } else {
            int c = !(fabs(g[0]) <= bound) ? 0 : !(fabs(g[1]) <= bound) ? 1 : 2;
            snprintf(what, sizeof what,
                     ": grain %zu is at %c = %.17g cm, beyond the +-%g cm any unwrapped trajectory stays within", i,
                     "xyz"[c], g[c], bound);
        }
        gt_die_frame(r, f, what);
    }
}

void gt_frame_finite(gf_reader *r, const gf_frame *f, unsigned fields)
{
    gt_frame_need(r, f, fields);
    for (int k = 0; k < GF_NFIELDS; k++)
        if (fields & GF_FIELD_BIT(k)) check_values(r, f, k, DBL_MAX);
}

void gt_frame_use(gf_reader *r, const gf_frame *f, unsigned fields)
{
    gt_frame_need(r, f, fields);
    for (int k = 0; k < GF_NFIELDS; k++)
        if (fields & GF_FIELD_BIT(k)) check_values(r, f, k, k == GF_POS ? GT_MAX_POSITION : DBL_MAX);
}

void gt_substrate_only(gf_reader *r, const char *name)
{
    gf_reader_stats st;
    gf_reader_get_stats(r, &st);
    uint32_t ns = gf_reader_substrate(r, NULL);
    int is_stdin = !strcmp(name, "-") || !strcmp(name, "(stdin)");
    if (ns && st.frames == 0 && !gf_scene_get(gf_reader_scene(r), "n"))
        gt_die("%s: holds a substrate (%u scatterers) and no frames, as mksubstrate writes: give a trajectory "
               "(gransim --substrate %s ... -o run.gfr)", is_stdin ? "(stdin)" : name, ns, is_stdin ? "FILE" : name);
}

gt_group *gt_groups(char **args, int nargs, int ensemble, int *ngroups)
{
    static char dash[] = "-";
    static char *stdin_only[] = {dash};
    if (nargs == 0) {
        args = stdin_only;
        nargs = 1;
    }
    int ng = ensemble ? nargs : 1;
    gt_group *g = calloc((size_t)ng, sizeof *g);
    if (!g) gt_die("out of memory");
    if (!ensemble) {
        g[0].paths = calloc((size_t)nargs, sizeof(char *));
        if (!g[0].paths) gt_die("out of memory");
        for (int i = 0; i < nargs; i++)
            if (!(g[0].paths[i] = strdup(args[i]))) gt_die("out of memory");
        g[0].n = nargs;
    } else {
        for (int i = 0; i < nargs; i++) {
            int parts = 1;
            for (const char *p = args[i]; *p; p++) parts += *p == ',';
            g[i].paths = calloc((size_t)parts, sizeof(char *));
            if (!g[i].paths) gt_die("out of memory");
            char *copy = strdup(args[i]), *save = NULL;
            if (!copy) gt_die("out of memory");
            for (char *tok = strtok_r(copy, ",", &save); tok; tok = strtok_r(NULL, ",", &save))
                if (!(g[i].paths[g[i].n++] = strdup(tok))) gt_die("out of memory");
            free(copy);
            if (g[i].n == 0) gt_usage("empty realisation '%s'", args[i]);
        }
    }
    *ngroups = ng;
    return g;
}

void gt_groups_free(gt_group *g, int ngroups)
{
    for (int i = 0; i < ngroups; i++) {
        for (int k = 0; k < g[i].n; k++) free(g[i].paths[k]);
        free(g[i].paths);
    }
    free(g);
}

void gt_table_header(FILE *f, int argc, char **argv, const gt_group *groups, int ngroups, const gf_scene *scene,
                     const char *columns)
{
    fprintf(f, "# %s (granular %s)\n# command:", gt_prog(), GT_VERSION);
    for (int i = 0; i < argc; i++) fprintf(f, " %s", argv[i]);
    fputc('\n', f);
    for (int g = 0; g < ngroups; g++) {
        fprintf(f, "# input%s:", ngroups > 1 ? " realisation" : "");
        for (int k = 0; k < groups[g].n; k++) fprintf(f, " %s", groups[g].paths[k]);
        fputc('\n', f);
    }
    if (scene) {
        for (size_t i = 0; i < gf_scene_count(scene); i++)
            fprintf(f, "# scene: %s = %s\n", gf_scene_key(scene, i), gf_scene_value(scene, i));
        for (size_t i = 0; i < gf_scene_history_count(scene); i++)
            fprintf(f, "# history: %s\n", gf_scene_history(scene, i));
    }
    fprintf(f, "# columns: %s\n", columns);
}

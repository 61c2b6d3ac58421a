/* gframe -- inspect, check, convert and repair granular frame streams.
 *
 *   gframe info    what a stream holds: scene, history, fields, sizes
 *   gframe verify  check every CRC, decode everything, check the end record
 *   gframe cat     concatenate, cut a time window, thin, drop fields, re-encode
 *   gframe dump    text columns for awk and gnuplot (or the substrate)
 *   gframe pack    the reverse of dump: text to stream
 *   gframe xyz     extended XYZ for OVITO or VMD
 *   gframe recover write the good part of a damaged stream with a proper end
 *
 * All the format knowledge is in libgframe; this file only moves frames
 * between the library and the user.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "gframe.h"
#include "gtool.h"

#define WINDOW_PARAMS GT_WINDOW_PARAMS, {"every", GT_INT, "1", "", "keep every k-th frame of the window", 0}

#define ENCODE_PARAMS                                                                          \
    {"encoding", GT_STR, "quant", "", "f64, f32 or quant, or per field: pos=quant,vel=f32", 0}, \
    {"quantum-pos", GT_NUM, GF_XSTR(GF_QUANTUM_POS), "cm", "position step of the quant encoding", 0},             \
    {"quantum-vel", GT_NUM, GF_XSTR(GF_QUANTUM_VEL), "cm/s", "velocity step of the quant encoding", 0},           \
    {"quantum-omega", GT_NUM, GF_XSTR(GF_QUANTUM_OMEGA), "rad/s", "angular velocity step of the quant encoding", 0}, \
    {"key-interval", GT_INT, "100", "frames", "a key frame (no delta coding) every this many", 0}, \
    {"level", GT_INT, "6", "", "deflate level, 1 (fast) to 9 (small)", 0}

static const gt_param info_params[] = {{NULL}};
static const gt_param verify_params[] = {
    {"quiet", GT_FLAG, NULL, "", "print nothing; the exit status says", 'q'}, {NULL}};
static const gt_param cat_params[] = {
    {"output", GT_STR, "-", "", "output stream file", 'o'},
    {"fields", GT_STR, "all", "", "fields to keep: pos, vel, omega, comma-separated, or all", 0},
    WINDOW_PARAMS,
    {"encoding", GT_STR, NULL, "", "f64, f32 or quant, or per field: pos=quant,vel=f32 (default: as the input)", 0},
    {"quantum-pos", GT_NUM, NULL, "cm", "position step of the quant encoding (default: as the input, else " GF_XSTR(GF_QUANTUM_POS) ")", 0},
    {"quantum-vel", GT_NUM, NULL, "cm/s", "velocity step of the quant encoding (default: as the input, else " GF_XSTR(GF_QUANTUM_VEL) ")", 0},
    {"quantum-omega", GT_NUM, NULL, "rad/s", "angular velocity step (default: as the input, else " GF_XSTR(GF_QUANTUM_OMEGA) ")", 0},
    {"key-interval", GT_INT, "100", "frames", "a key frame (no delta coding) every this many", 0},
    {"level", GT_INT, "6", "", "deflate level, 1 (fast) to 9 (small)", 0},
    {NULL}};
static const gt_param dump_params[] = {
    {"output", GT_STR, "-", "", "output text file", 'o'},
    {"fields", GT_STR, "all", "", "fields to print: pos, vel, omega, or all", 0},
    {"particle", GT_INT, NULL, "", "print only this grain (0-based id)", 0},
    {"substrate", GT_FLAG, NULL, "", "print the scatterer centres (columns k x y) instead", 0},
    WINDOW_PARAMS, {NULL}};
static const gt_param pack_params[] = {
    {"output", GT_STR, "-", "", "output stream file", 'o'},
    {"scene", GT_STR, NULL, "", "file of `key = value` scene lines added to those of the text", 0},
    {"substrate", GT_STR, NULL, "", "text file of scatterer centres, `x y` per line", 0},
    {"dt", GT_NUM, NULL, "s", "timestep of a LAMMPS dump's run: a frame's time is its step times dt", 0},
    {"unwrap", GT_FLAG, NULL, "", "unwrap wrapped positions by the minimum image between frames", 0},
    ENCODE_PARAMS, {NULL}};
static const gt_param xyz_params[] = {
    {"output", GT_STR, "-", "", "output text file", 'o'},
    {"unwrapped", GT_FLAG, NULL, "", "keep unwrapped positions (default: wrap into the box)", 0},
    {"substrate", GT_FLAG, NULL, "", "add the scatterers to every frame as species S", 0},
    WINDOW_PARAMS, {NULL}};
static const gt_param recover_params[] = {
    {"output", GT_STR, NULL, "", "output stream file (required)", 'o'}, {NULL}};

static const char *about_common =
    "Reads the files given, in order, as one trajectory; no file or '-' means standard input.";

static const struct sub {
    const char *name;
    gt_tool tool;
    int (*run)(gt_opts *o, int argc, char **argv);
} *current;

/* ---- shared pieces ----------------------------------------------------- */

/* Writer over an output, with the input scene plus our history line. */
static gf_writer *open_writer(gt_output *out, const gf_scene *scene, int argc, char **argv, const gf_write_opts *wo)
{
    gf_scene *s = gf_scene_dup(scene);
    if (!s || gf_scene_add_history(s, "gframe", GT_VERSION, argc, argv)) gt_die("out of memory");
    gf_writer *w;
    int rc = gf_writer_open(&w, out->fd, gt_output_name(out), s, wo);
    gf_scene_free(s);
    if (rc) gt_output_fail(out, rc);
    return w;
}

static void writer_failed(gf_writer *w, gt_output *out, int rc)
{
    if (w) gf_writer_abandon(w);
    gt_output_fail(out, rc);
}

static void finish_writer(gf_writer *w, gt_output *out)
{
    int rc = gf_writer_close(w);
    if (rc) writer_failed(NULL, out, rc);
    gt_output_commit(out);
}

/* ---- info -------------------------------------------------------------- */

/* A checkpoint file (gransim --checkpoint) holds no frames: say where its
 * checkpoints are, which is what one wants to know of it. */
static void print_checkpoints(const gt_opts *o)
{
    gf_reader *r = gt_open_inputs(o->args, o->nargs);
    uint32_t type;
    const void *pl;
    uint64_t len;
    while (gf_reader_next_raw(r, &type, &pl, &len) == GF_OK) {
        if (type != GF_REC_CHECKPOINT) continue;
        double t;
        uint64_t step;
        gf_item it[16];
        size_t ni = 0;
        if (gf_reader_checkpoint(r, pl, len, &t, &step, it, 16, &ni)) continue;
        printf("  at t = %.9g s (step %llu), %zu items:", t, (unsigned long long)step, ni);
        for (size_t k = 0; k < ni; k++) printf(" %s", it[k].name);
        printf("\n");
    }
    gf_reader_close(r);
}

/* Scene value `key` as a number, or def when absent or not a number. */
static double scene_num(const gf_scene *s, const char *key, double def)
{
    double v;
    return gf_scene_get_double(s, key, &v) == GF_OK ? v : def;
}

static int run_info(gt_opts *o, int argc, char **argv)
{
    (void)argc, (void)argv;
    gf_reader *r = gt_open_inputs(o->args, o->nargs);
    gf_reader_want(r, 0); /* count and check CRCs; inflate nothing */
    const gf_scene *s = gf_reader_scene(r);
    unsigned major, minor;
    gf_reader_version(r, &major, &minor);
    double t0 = NAN, t1 = NAN;
    uint32_t n = 0;
    gf_frame f;
    int rc;
    uint64_t frames = 0;
    while ((rc = gf_reader_next_frame(r, &f)) == GF_OK) {
        if (!frames) t0 = f.time;
        t1 = f.time;
        n = f.n;
        frames++;
    }
    printf("files: %d\nformat: %u.%u\nscene:\n", o->nargs ? o->nargs : 1, major, minor);
    for (size_t i = 0; i < gf_scene_count(s); i++) printf("  %s = %s\n", gf_scene_key(s, i), gf_scene_value(s, i));
    printf("history:\n");
    for (size_t i = 0; i < gf_scene_history_count(s); i++) printf("  %s\n", gf_scene_history(s, i));
    printf("substrate: %u scatterers\n", gf_reader_substrate(r, NULL));
    printf("particles: %u\n", n);
    gf_reader_stats st;
    gf_reader_get_stats(r, &st);
    printf("frames: %llu", (unsigned long long)frames);
    if (frames) printf(" (t = %.9g .. %.9g s", t0, t1);
    if (frames > 1) printf(", every %.6g s", (t1 - t0) / (double)(frames - 1));
    if (frames) printf(")");
    /* a stream closed cleanly need not hold the whole run: gransim stopped
     * by SIGINT or SIGTERM closes it too (gransim(1)); its scene says how
     * far the run was to go */
    double want = scene_num(s, "transient", NAN) + scene_num(s, "time", NAN), every = scene_num(s, "every", NAN);
    if (frames && every > 0 && t1 < want - 1.5 * every)
        printf("\nshort: the scene asks for frames to t = %.9g s (a run stopped early, or a window of one)", want);
    printf("\ncheckpoints: %llu\n", (unsigned long long)st.checkpoints);
    if (st.checkpoints && !frames && rc == GF_END) print_checkpoints(o);
    uint64_t stored = 0, raw = 0;
    printf("fields:\n");
    for (int k = 0; k < GF_NFIELDS; k++) {
        if (st.encoding[k] < 0) continue;
        stored += st.stored_bytes[k];
        raw += st.raw_bytes[k];
        double pf = frames && n ? (double)st.stored_bytes[k] / ((double)frames * n) : 0;
        printf("  %-6s %-5s", gf_field_name(k), gf_encoding_name(st.encoding[k]));
        if (st.encoding[k] == GF_ENC_QUANT) printf(" quantum %-8g", st.quantum[k]);
        else printf("                 ");
        printf(" %8.3f bytes per particle-frame, ratio %.2f to f64\n", pf,
               st.stored_bytes[k] ? (double)st.raw_bytes[k] / (double)st.stored_bytes[k] : 0);
    }
    if (frames && n)
        printf("frame data: %llu bytes, %.3f bytes per particle-frame, ratio %.2f to f64\n",
               (unsigned long long)stored, (double)stored / ((double)frames * n), stored ? (double)raw / (double)stored : 0);
    printf("end record: %s\nindex: %s\n", rc == GF_END ? "present" : "MISSING", st.has_index ? "present" : "absent");
    if (rc != GF_END) gt_die_reader(r, rc);
    gf_reader_close(r);
    gt_close_stdout();
    return 0;
}

/* ---- verify ------------------------------------------------------------ */

static int run_verify(gt_opts *o, int argc, char **argv)
{
    (void)argc, (void)argv;
    int quiet = gt_flag(o, "quiet");
    gf_reader *r = NULL;
    static const char *dash[] = {"-"};
    const char *const *paths = o->nargs ? (const char *const *)o->args : dash;
    size_t np = o->nargs ? (size_t)o->nargs : 1;
    if (np == 1 && !strcmp(paths[0], "-") && isatty(0))
        gt_usage("no input: give a stream file or pipe one into standard input");
    int rc = gf_reader_open(&r, paths, np);
    uint64_t frames = 0;
    gf_frame f;
    if (!rc) {
        /* every block inflated and checked, its values finite, the index
         * what the frames are; nothing decoded, so memory stays that of one
         * block whatever the grain count (gframe(5), MEMORY) */
        gf_reader_want(r, 0);
        gf_reader_check(r, GF_CHECK_BLOCKS | GF_CHECK_VALUES | GF_CHECK_INDEX);
    }
    while (!rc && (rc = gf_reader_next_frame(r, &f)) == GF_OK) frames++;
    if (rc != GF_END) {
        if (!quiet) {
            if (r) gt_warn_reader(r, rc);
            else gt_warn("%s", gf_strerror(rc));
        }
        gf_reader_close(r);
        return GT_EXIT_DATA;
    }
    gf_reader_stats st;
    gf_reader_get_stats(r, &st);
    if (!quiet)
        printf("ok: %zu file%s, %llu records, %llu frames, %llu checkpoints, every CRC and the end record%s good\n",
               np, np > 1 ? "s" : "", (unsigned long long)st.records, (unsigned long long)frames,
               (unsigned long long)st.checkpoints, np > 1 ? "s" : "");
    gf_reader_close(r);
    if (!quiet) gt_close_stdout();
    return 0;
}

/* ---- cat --------------------------------------------------------------- */

/* The scene of a window of a stream, stated truly (gframe(5), FRAME NAMES):
 * every k-th frame kept makes every k times longer and the spacing k times
 * more steps (every-steps), so that the tools still name each frame as the
 * run did and lags by the real interval; a window cut at --to records only
 * up to it (time), so that gframe info does not call it short. */
static gf_scene *derived_scene(const gf_scene *in, const gt_window *win)
{
    gf_scene *s = gf_scene_dup(in);
    if (!s) gt_die("out of memory");
    int rc = gf_naming_thin(s, (uint64_t)win->every);
    if (rc == GF_EFORMAT) gt_die("scene key every-steps = '%s' is not a whole number of steps >= 1", gf_scene_get(in, "every-steps"));
    if (rc) gt_die("out of memory");
    double tr, time;
    if (win->have_to && gf_scene_get_double(s, "transient", &tr) == GF_OK &&
        gf_scene_get_double(s, "time", &time) == GF_OK && win->to - tr < time && win->to - tr > 0 &&
        gf_scene_set_double(s, "time", win->to - tr))
        gt_die("out of memory");
    return s;
}

static int run_cat(gt_opts *o, int argc, char **argv)
{
    unsigned fields;
    if (gf_fields_from_list(gt_str(o, "fields"), &fields)) gt_usage("--fields: unknown field in '%s'", gt_str(o, "fields"));
    gt_window win;
    gt_window_init(&win, o);
    gf_write_opts wo;
    gt_write_opts(o, &wo);
    gf_reader *r = gt_open_inputs(o->args, o->nargs);
    gf_reader_want(r, fields);
    gt_output out;
    gt_output_open(&out, gt_str(o, "output"), 1);
    /* Unless told otherwise, keep each field's encoding and quantum as the
     * input has them: re-encoding is a choice, never a side effect. */
    gf_frame f;
    int rc = gt_window_next(r, &win, &f);
    gf_reader_stats st;
    gf_reader_get_stats(r, &st);
    static const char *const qkeys[GF_NFIELDS] = {"quantum-pos", "quantum-vel", "quantum-omega"};
    for (int k = 0; k < GF_NFIELDS; k++) {
        if (st.encoding[k] < 0) continue;
        if (!gt_str(o, "encoding")) wo.encoding[k] = st.encoding[k];
        if (!gt_str(o, qkeys[k]) && st.encoding[k] == GF_ENC_QUANT) wo.quantum[k] = st.quantum[k];
    }
    gf_scene *sc = derived_scene(gf_reader_scene(r), &win);
    gf_writer *w = open_writer(&out, sc, argc, argv, &wo);
    gf_scene_free(sc);
    const double *xy;
    uint32_t ns = gf_reader_substrate(r, &xy);
    int wrc = ns ? gf_writer_put_substrate(w, ns, xy) : GF_OK;
    if (wrc) writer_failed(w, &out, wrc);
    for (; rc == GF_OK; rc = gt_window_next(r, &win, &f)) {
        f.fields &= fields;
        rc = gf_writer_put_frame(w, &f);
        if (rc == GF_ERANGE) {
            /* a value the output's encoding cannot hold: say which */
            gf_writer_abandon(w);
            gt_output_abort(&out);
            gt_frame_finite(r, &f, f.fields);
            gt_die_frame(r, &f, ": a value too large for the quant encoding's quantum (try --encoding f64)");
        }
        if (rc) writer_failed(w, &out, rc);
    }
    if (rc != GF_END) {
        gf_writer_abandon(w);
        gt_output_abort(&out);
        gt_die_reader(r, rc);
    }
    finish_writer(w, &out);
    gf_reader_close(r);
    return 0;
}

/* ---- dump -------------------------------------------------------------- */

static void print_header(FILE *out, const gf_scene *s, const char *what)
{
    fprintf(out, "# gframe dump (granular %s): %s\n", GT_VERSION, what);
    for (size_t i = 0; i < gf_scene_count(s); i++) fprintf(out, "# %s = %s\n", gf_scene_key(s, i), gf_scene_value(s, i));
    for (size_t i = 0; i < gf_scene_history_count(s); i++) fprintf(out, "# history: %s\n", gf_scene_history(s, i));
}

static const char *const column_names[GF_NFIELDS] = {" x y z", " vx vy vz", " wx wy wz"};
static const char *const column_units[GF_NFIELDS] = {", x y z cm", ", vx vy vz cm/s", ", wx wy wz rad/s"};

/* The columns, then each column's unit ("# units: t s, id none, x y z cm"):
 * pack reads the first line, people the second. */
static void print_columns(FILE *out, unsigned fields)
{
    fprintf(out, "# columns: t id");
    for (int k = 0; k < GF_NFIELDS; k++)
        if (fields & GF_FIELD_BIT(k)) fputs(column_names[k], out);
    fprintf(out, "\n# units: t s, id none (grain number)");
    for (int k = 0; k < GF_NFIELDS; k++)
        if (fields & GF_FIELD_BIT(k)) fputs(column_units[k], out);
    fputc('\n', out);
}

static int run_dump(gt_opts *o, int argc, char **argv)
{
    (void)argc, (void)argv;
    unsigned fields;
    if (gf_fields_from_list(gt_str(o, "fields"), &fields)) gt_usage("--fields: unknown field in '%s'", gt_str(o, "fields"));
    gt_window win;
    gt_window_init(&win, o);
    long only = gt_str(o, "particle") ? gt_int(o, "particle", 0, GF_MAX_PARTICLES - 1) : -1;
    gf_reader *r = gt_open_inputs(o->args, o->nargs);
    gt_output out;
    FILE *fp = gt_text_open(gt_str(o, "output"), &out);
    if (gt_flag(o, "substrate")) {
        const double *xy;
        uint32_t ns = gf_reader_substrate(r, &xy);
        if (!ns) gt_die("%s: the stream has no substrate", o->nargs ? o->args[0] : "(stdin)");
        print_header(fp, gf_reader_scene(r), "scatterer centres");
        fprintf(fp, "# columns: k x y (cm)\n");
        for (uint32_t k = 0; k < ns; k++) fprintf(fp, "%u %.17g %.17g\n", k, xy[2 * k], xy[2 * k + 1]);
        gt_text_close(fp, &out);
        gf_reader_close(r);
        return 0;
    }
    gf_reader_want(r, fields);
    /* a grain the scene says is not there is refused before any output */
    double nscene;
    if (only >= 0 && gf_scene_get_double(gf_reader_scene(r), "n", &nscene) == GF_OK && (double)only >= nscene)
        gt_die("--particle %ld: the stream has %.0f grains", only, nscene);
    print_header(fp, gf_reader_scene(r), "frames");
    /* "all" means every field the stream holds: known at the first frame */
    int all = !strcmp(gt_str(o, "fields"), "all");
    if (!all) print_columns(fp, fields);
    gf_frame f;
    int rc;
    int checked = 0;
    while ((rc = gt_window_next(r, &win, &f)) == GF_OK) {
        if (!checked) {
            if (only >= (long)f.n) gt_die("--particle %ld: the stream has %u grains", only, f.n);
            if (all) fields &= f.fields;
            if ((f.fields & fields) != fields) gt_die("the stream lacks some of the fields asked for");
            if (all) print_columns(fp, fields);
            checked = 1;
        }
        /* a later frame may lack a field the first had (gframe(5)): the
         * columns cannot be filled */
        gt_frame_need(r, &f, fields);
        uint32_t lo = only >= 0 ? (uint32_t)only : 0, hi = only >= 0 ? (uint32_t)only + 1 : f.n;
        for (uint32_t i = lo; i < hi; i++) {
            fprintf(fp, "%.17g %u", f.time, i);
            for (int k = 0; k < GF_NFIELDS; k++)
                if (fields & GF_FIELD_BIT(k))
                    fprintf(fp, " %.17g %.17g %.17g", f.data[k][3 * i], f.data[k][3 * i + 1], f.data[k][3 * i + 2]);
            fputc('\n', fp);
        }
        if (ferror(fp)) break;
    }
    if (rc != GF_END && rc != GF_OK) {
        gt_output_abort(&out);
        gt_die_reader(r, rc);
    }
    if (all && !checked) print_columns(fp, fields);
    gt_text_close(fp, &out);
    gf_reader_close(r);
    return 0;
}

/* ---- pack -------------------------------------------------------------- */

/* One text line split into numbers; returns how many. */
static int split_numbers(char *line, double *v, int max, int *bad)
{
    int n = 0;
    char *p = line;
    *bad = 0;
    for (;;) {
        while (isspace((unsigned char)*p)) p++;
        if (!*p) break;
        char *end;
        errno = 0;
        double d = strtod(p, &end);
        if (end == p || (!isspace((unsigned char)*end) && *end) || errno == ERANGE || !isfinite(d)) {
            *bad = 1;
            return n;
        }
        if (n < max) v[n] = d;
        n++;
        p = end;
    }
    return n;
}

static int is_scene_line(const char *s, char *key, size_t keylen, const char **value)
{
    /* "# key = value" with a plain key */
    const char *p = s + 1;
    while (*p == ' ' || *p == '\t') p++;
    const char *k = p;
    while (isalnum((unsigned char)*p) || *p == '_' || *p == '-' || *p == '.') p++;
    if (p == k || (size_t)(p - k) >= keylen) return 0;
    const char *ke = p;
    while (*p == ' ' || *p == '\t') p++;
    if (*p != '=') return 0;
    p++;
    while (*p == ' ' || *p == '\t') p++;
    memcpy(key, k, (size_t)(ke - k));
    key[ke - k] = 0;
    *value = p;
    return 1;
}

typedef struct {
    double *v[GF_NFIELDS];
    size_t cap, n;
} pack_frame;

static void pack_grow(pack_frame *pf, size_t n)
{
    if (n <= pf->cap) return;
    size_t c = pf->cap ? pf->cap * 2 : 1024;
    while (c < n) c *= 2;
    for (int k = 0; k < GF_NFIELDS; k++) {
        pf->v[k] = realloc(pf->v[k], c * 3 * sizeof(double));
        if (!pf->v[k]) gt_die("out of memory");
    }
    pf->cap = c;
}

/* A frame's step: the integration step its time is, when the scene gives
 * dt (so that a dumped stream packed again names its frames as before,
 * gframe(5) FRAME NAMES), else its number. */
static uint64_t pack_step(double t, double dt, uint64_t nframe)
{
    if (!(dt > 0) || !(t >= 0) || t / dt > 9e15) return nframe;
    return (uint64_t)llround(t / dt);
}

static void pack_scene_num(gf_scene *s, const char *key, double v)
{
    if (!gf_scene_get(s, key) && gf_scene_set_double(s, key, v)) gt_die("out of memory");
}

typedef struct {
    gf_frame f;
    double *buf;
} held_frame;

/* A LAMMPS frame as a gframe frame (its arrays, not copied). */
static gf_frame lammps_frame(const gt_lammps_frame *lf, double dt)
{
    gf_frame f = {.time = dt > 0 ? (double)lf->step * dt : lf->time, .step = lf->step, .n = lf->n,
                  .fields = lf->fields};
    f.data[GF_POS] = lf->pos;
    f.data[GF_VEL] = lf->vel;
    f.data[GF_OMEGA] = lf->omega;
    return f;
}

static void hold(held_frame *h, const gf_frame *f)
{
    h->f = *f;
    h->buf = malloc(9 * (size_t)f->n * sizeof *h->buf + 1);
    if (!h->buf) gt_die("out of memory");
    for (int k = 0; k < GF_NFIELDS; k++) {
        memcpy(h->buf + 3 * (size_t)f->n * (size_t)k, f->data[k], 3 * (size_t)f->n * sizeof *h->buf);
        h->f.data[k] = h->buf + 3 * (size_t)f->n * (size_t)k;
    }
}

/* gframe pack of a LAMMPS or LIGGGHTS dump (gt_lammps.c): the scene from
 * the box, the atoms and the steps (L, n, sigma, dt, transient, every,
 * every-steps, source), each key unless --scene gives it; the first two
 * frames are read before the stream is opened, for the frame interval. */
static int pack_lammps(gt_opts *o, int argc, char **argv, FILE *in, const char *inname, gf_scene *scene,
                       const char *first, const gf_write_opts *wo)
{
    double dt = gt_str(o, "dt") ? gt_num(o, "dt", 1e-300, INFINITY) : 0;
    if (gt_str(o, "substrate")) gt_usage("--substrate goes with gframe's own text, not a LAMMPS dump");
    gt_lammps *d = gt_lammps_open(in, inname, first);
    gt_lammps_frame *lf;
    if (gt_lammps_next(d, &lf)) gt_die("%s: no frame", inname);
    if (!(dt > 0) && isnan(lf->time))
        gt_usage("%s: a LAMMPS dump gives steps, not times: give --dt, the timestep of its run (s)", inname);
    double L = lf->hi[0] - lf->lo[0], Ly = lf->hi[1] - lf->lo[1], lo[3], hi[3];
    memcpy(lo, lf->lo, sizeof lo);
    memcpy(hi, lf->hi, sizeof hi);
    if (fabs(L - Ly) > 1e-9 * L)
        gt_die("%s:%ld: the box is %.9g x %.9g cm in x and y: gframe needs a square box (one side L)", inname, lf->line,
               L, Ly);
    double sL;
    if (gf_scene_get_double(scene, "L", &sL) == GF_OK && fabs(sL - L) > 1e-9 * L)
        gt_die("%s: --scene gives L = %.9g, the dump's box has side %.9g cm", inname, sL, L);
    pack_scene_num(scene, "L", L);
    pack_scene_num(scene, "n", lf->n);
    if (lf->has_radius) {
        double r0 = lf->radius[0];
        int equal = 1;
        for (uint32_t i = 1; i < lf->n; i++) equal &= fabs(lf->radius[i] - r0) <= 1e-12 * r0;
        if (equal) pack_scene_num(scene, "sigma", 2 * r0);
        else if (!gf_scene_get(scene, "sigma"))
            gt_warn("%s: the grains' diameters differ: no sigma in the scene (rdf needs one: give it with --scene)",
                    inname);
    }
    if (dt > 0) {
        pack_scene_num(scene, "dt", dt);
        pack_scene_num(scene, "transient", (double)lf->step * dt);
    }
    char *cols = strdup(lf->columns), *src = NULL;
    if (!cols) gt_die("out of memory");
    size_t sl = strlen(inname) + strlen(cols) + 64;
    if (!(src = malloc(sl))) gt_die("out of memory");
    snprintf(src, sl, "LAMMPS dump %s (columns %s)", inname, cols);
    if (!gf_scene_get(scene, "source") && gf_scene_set(scene, "source", src)) gt_die("out of memory");
    free(src);
    held_frame first_frame;
    gf_frame f0 = lammps_frame(lf, dt);
    hold(&first_frame, &f0);
    long line0 = lf->line;
    int more = !gt_lammps_next(d, &lf);
    if (more && lf->step > first_frame.f.step && dt > 0) {
        uint64_t m = lf->step - first_frame.f.step;
        pack_scene_num(scene, "every", (double)m * dt);
        char buf[32];
        snprintf(buf, sizeof buf, "%llu", (unsigned long long)m);
        if (!gf_scene_get(scene, "every-steps") && gf_scene_set(scene, "every-steps", buf)) gt_die("out of memory");
    }
    if (gf_scene_add_history(scene, "gframe", GT_VERSION, argc, argv)) gt_die("out of memory");
    gt_scene_check_values(scene, inname);
    gt_box_check(inname, scene, &first_frame.f, 1);
    gt_unwrap uw;
    gt_unwrap_init(&uw, L, gt_flag(o, "unwrap") ? GT_WRAP_UNWRAP : GT_WRAP_REFUSE);

    gt_output out;
    gt_output_open(&out, gt_str(o, "output"), 1);
    gf_writer *w;
    int rc = gf_writer_open(&w, out.fd, gt_output_name(&out), scene, wo);
    if (rc) writer_failed(NULL, &out, rc);
    long nframe = 0;
    gf_frame *f = &first_frame.f;
    uint64_t last_step = 0;
    for (;;) {
        if (nframe > 0) {
            if (!more) break;
            gf_frame g = lammps_frame(lf, dt);
            for (int c = 0; c < 3; c++)
                if (lf->lo[c] != lo[c] || lf->hi[c] != hi[c])
                    gt_die("%s:%ld: the box changes at timestep %llu (%c from %g %g to %g %g): gframe keeps one box",
                           inname, lf->line, (unsigned long long)lf->step, "xyz"[c], lo[c], hi[c], lf->lo[c], lf->hi[c]);
            if (lf->step <= last_step)
                gt_die("%s:%ld: timestep %llu after %llu: the steps of a dump must increase", inname, lf->line,
                       (unsigned long long)lf->step, (unsigned long long)last_step);
            if (isnan(g.time)) gt_die("%s:%ld: no ITEM: TIME in this frame: give --dt", inname, lf->line);
            *f = g;
        }
        gt_unwrap_frame(&uw, inname, f, nframe);
        rc = gf_writer_put_frame(w, f);
        if (rc == GF_EINVAL) gt_die("%s:%ld: frame at t = %.9g: time goes back", inname, nframe ? lf->line : line0, f->time);
        if (rc == GF_ERANGE)
            gt_die("%s:%ld: frame at t = %.9g: a value too large for the quant encoding (try --encoding f64)", inname,
                   nframe ? lf->line : line0, f->time);
        if (rc) writer_failed(w, &out, rc);
        last_step = f->step;
        nframe++;
        if (nframe > 1) more = !gt_lammps_next(d, &lf);
    }
    if (in != stdin) fclose(in);
    finish_writer(w, &out);
    gt_unwrap_free(&uw);
    free(first_frame.buf);
    free(cols);
    gt_lammps_close(d);
    gf_scene_free(scene);
    return 0;
}

static int run_pack(gt_opts *o, int argc, char **argv)
{
    if (o->nargs > 1) gt_usage("pack reads one text file (or standard input)");
    const char *inpath = o->nargs ? o->args[0] : "-";
    FILE *in = strcmp(inpath, "-") ? fopen(inpath, "r") : stdin;
    if (!in) gt_die("%s: %s", inpath, strerror(errno));
    const char *inname = strcmp(inpath, "-") ? inpath : "(stdin)";
    gf_write_opts wo;
    gt_write_opts(o, &wo);
    gf_scene *scene = gf_scene_new();
    if (!scene) gt_die("out of memory");
    if (gt_str(o, "scene")) {
        FILE *sf = fopen(gt_str(o, "scene"), "r");
        if (!sf) gt_die("%s: %s", gt_str(o, "scene"), strerror(errno));
        char *text = NULL;
        size_t cap = 0, len = 0;
        char buf[4096];
        size_t k;
        while ((k = fread(buf, 1, sizeof buf, sf)) > 0) {
            if (len + k + 1 > cap) {
                cap = (len + k + 1) * 2;
                text = realloc(text, cap);
                if (!text) gt_die("out of memory");
            }
            memcpy(text + len, buf, k);
            len += k;
        }
        fclose(sf);
        int line = 0;
        if (gf_scene_from_text(scene, text ? text : "", len, &line))
            gt_die("%s:%d: expected 'key = value'", gt_str(o, "scene"), line);
        free(text);
    }
    /* Header: scene lines and the columns line. */
    char *line = NULL;
    size_t linecap = 0;
    ssize_t ll;
    long lineno = 0;
    unsigned fields = 0;
    int ncols = 0;
    ll = getline(&line, &linecap, in);
    if (ll >= 0 && gt_lammps_is_dump(line)) {
        int rc = pack_lammps(o, argc, argv, in, inname, scene, line, &wo);
        free(line);
        return rc;
    }
    for (; ll >= 0; ll = getline(&line, &linecap, in)) {
        lineno++;
        if (line[0] != '#') break;
        char key[128];
        const char *value;
        line[strcspn(line, "\r\n")] = 0;
        if (!strncmp(line, "# columns:", 10)) {
            /* which fields the numbers hold: "t id", then whole triples in
             * the order dump prints them */
            static const char *const triple[GF_NFIELDS][3] = {{"x", "y", "z"}, {"vx", "vy", "vz"}, {"wx", "wy", "wz"}};
            char *tok[2 + 3 * GF_NFIELDS + 1];
            int nt = 0;
            for (char *t = strtok(line + 10, " \t"); t; t = strtok(NULL, " \t")) {
                if (nt == (int)(sizeof tok / sizeof *tok)) gt_die("%s:%ld: too many columns", inname, lineno);
                tok[nt++] = t;
            }
            if (nt < 2 || strcmp(tok[0], "t") || strcmp(tok[1], "id"))
                gt_die("%s:%ld: columns must start with 't id'", inname, lineno);
            int at = 2, next = 0;
            while (at < nt) {
                int k = next;
                while (k < GF_NFIELDS && strcmp(tok[at], triple[k][0])) k++;
                if (k == GF_NFIELDS || at + 3 > nt || strcmp(tok[at + 1], triple[k][1]) || strcmp(tok[at + 2], triple[k][2]))
                    gt_die("%s:%ld: expected columns 't id' then 'x y z', 'vx vy vz', 'wx wy wz' in that order, "
                           "each whole, at '%s'", inname, lineno, tok[at]);
                fields |= GF_FIELD_BIT(k);
                next = k + 1;
                at += 3;
            }
            ncols = 2;
            for (int k = 0; k < GF_NFIELDS; k++) ncols += (fields & GF_FIELD_BIT(k)) ? 3 : 0;
        } else if (!strncmp(line, "# history:", 10)) {
            /* carried over by scene text parsing */
            const char *h = line + 2;
            if (gf_scene_from_text(scene, h, strlen(h), NULL)) gt_die("out of memory");
        } else if (is_scene_line(line, key, sizeof key, &value)) {
            if (!gf_scene_get(scene, key) && gf_scene_set(scene, key, value))
                gt_die("%s:%ld: bad scene line", inname, lineno);
        }
    }
    if (!ncols) gt_die("%s: no '# columns: t id x y z ...' header line", inname);
    if (gf_scene_add_history(scene, "gframe", GT_VERSION, argc, argv)) gt_die("out of memory");
    gt_scene_check_values(scene, inname);
    double sdt, sL;
    if (gf_scene_get_double(scene, "dt", &sdt) != GF_OK) sdt = 0;
    gt_unwrap uw;
    gt_unwrap_init(&uw, gf_scene_get_double(scene, "L", &sL) == GF_OK ? sL : 0, gt_flag(o, "unwrap") ? GT_WRAP_UNWRAP : GT_WRAP_REFUSE);

    double *sub = NULL;
    size_t nsub = 0, subcap = 0;
    if (gt_str(o, "substrate")) {
        const char *sp = gt_str(o, "substrate");
        FILE *sf = fopen(sp, "r");
        if (!sf) gt_die("%s: %s", sp, strerror(errno));
        char *sl = NULL;
        size_t scap = 0;
        long sn = 0;
        while (getline(&sl, &scap, sf) >= 0) {
            sn++;
            if (sl[0] == '#' || sl[strspn(sl, " \t\r\n")] == 0) continue;
            double v[3];
            int bad, k = split_numbers(sl, v, 3, &bad);
            if (bad || (k != 2 && k != 3)) gt_die("%s:%ld: expected 'x y' or 'k x y'", sp, sn);
            if (nsub == subcap) {
                subcap = subcap ? 2 * subcap : 1024;
                sub = realloc(sub, subcap * 2 * sizeof *sub);
                if (!sub) gt_die("out of memory");
            }
            sub[2 * nsub] = v[k - 2];
            sub[2 * nsub + 1] = v[k - 1];
            nsub++;
        }
        free(sl);
        fclose(sf);
    }

    gt_output out;
    gt_output_open(&out, gt_str(o, "output"), 1);
    gf_writer *w;
    int rc = gf_writer_open(&w, out.fd, gt_output_name(&out), scene, &wo);
    if (rc) writer_failed(NULL, &out, rc);
    if (nsub && (rc = gf_writer_put_substrate(w, (uint32_t)nsub, sub))) writer_failed(w, &out, rc);
    pack_frame pf = {0};
    double t = NAN;
    long tline = 0; /* line of the frame's first grain, for messages */
    size_t nper = 0; /* grains per frame, from the first */
    uint64_t nframe = 0;
    double v[2 + 3 * GF_NFIELDS];
    int have_line = ll >= 0;
    for (;;) {
        int end = !have_line;
        if (!end) {
            if (line[0] == '#' || line[strspn(line, " \t\r\n")] == 0) goto next;
            int bad, k = split_numbers(line, v, (int)(sizeof v / sizeof *v), &bad);
            if (bad) gt_die("%s:%ld: not a number", inname, lineno);
            if (k != ncols) gt_die("%s:%ld: expected %d columns, found %d", inname, lineno, ncols, k);
            if (pf.n && v[0] != t) end = 1; /* frame complete */
        }
        if (end && pf.n) {
            if (nper && pf.n != nper) gt_die("%s:%ld: frame at t = %.9g has %zu grains, the first had %zu", inname, tline, t, pf.n, nper);
            nper = pf.n;
            gf_frame fr = {.time = t, .step = pack_step(t, sdt, nframe), .n = (uint32_t)pf.n, .fields = fields};
            for (int k = 0; k < GF_NFIELDS; k++) fr.data[k] = pf.v[k];
            if (nframe == 0) gt_box_check(inname, scene, &fr, 1);
            gt_unwrap_frame(&uw, inname, &fr, (long)nframe);
            rc = gf_writer_put_frame(w, &fr);
            if (rc == GF_EINVAL) gt_die("%s:%ld: frame at t = %.9g: time goes back", inname, tline, t);
            if (rc == GF_ERANGE) gt_die("%s:%ld: frame at t = %.9g: a value too large for the quant encoding (try --encoding f64)", inname, tline, t);
            if (rc) writer_failed(w, &out, rc);
            nframe++;
            pf.n = 0;
        }
        if (!have_line) break;
        if (pf.n == 0) {
            t = v[0];
            tline = lineno;
        }
        if (v[1] != (double)pf.n)
            gt_die("%s:%ld: grain id %.17g where %zu was expected (ids run 0..N-1 in each frame)", inname, lineno, v[1], pf.n);
        pack_grow(&pf, pf.n + 1);
        int c = 2;
        for (int k = 0; k < GF_NFIELDS; k++)
            if (fields & GF_FIELD_BIT(k)) {
                memcpy(&pf.v[k][3 * pf.n], &v[c], 3 * sizeof(double));
                c += 3;
            }
        pf.n++;
    next:
        ll = getline(&line, &linecap, in);
        lineno++;
        have_line = ll >= 0;
    }
    if (ferror(in)) gt_die("%s: %s", inname, strerror(errno));
    if (in != stdin) fclose(in);
    finish_writer(w, &out);
    gt_unwrap_free(&uw);
    for (int k = 0; k < GF_NFIELDS; k++) free(pf.v[k]);
    free(line);
    free(sub);
    gf_scene_free(scene);
    return 0;
}

/* ---- xyz --------------------------------------------------------------- */

static int run_xyz(gt_opts *o, int argc, char **argv)
{
    (void)argc, (void)argv;
    gt_window win;
    gt_window_init(&win, o);
    int unwrapped = gt_flag(o, "unwrapped"), with_sub = gt_flag(o, "substrate");
    gf_reader *r = gt_open_inputs(o->args, o->nargs);
    gf_reader_want(r, GF_FIELD_BIT(GF_POS) | GF_FIELD_BIT(GF_VEL));
    const gf_scene *s = gf_reader_scene(r);
    double L = scene_num(s, "L", NAN), h = scene_num(s, "gap", 1.0);
    double rad = scene_num(s, "sigma", 0.44) / 2, srad = scene_num(s, "scatterer-diameter", 0.2) / 2;
    if (!unwrapped && !(L > 0)) gt_die("the scene has no box side L to wrap into (use --unwrapped)");
    const double *xy;
    uint32_t ns = with_sub ? gf_reader_substrate(r, &xy) : 0;
    gt_output out;
    FILE *fp = gt_text_open(gt_str(o, "output"), &out);
    gf_frame f;
    int rc;
    while ((rc = gt_window_next(r, &win, &f)) == GF_OK) {
        int hv = (f.fields & GF_FIELD_BIT(GF_VEL)) != 0;
        gt_frame_use(r, &f, GF_FIELD_BIT(GF_POS) | (hv ? GF_FIELD_BIT(GF_VEL) : 0));
        fprintf(fp, "%u\n", f.n + ns);
        if (L > 0) fprintf(fp, "Lattice=\"%.9g 0 0 0 %.9g 0 0 0 %.9g\" pbc=\"T T F\" ", L, L, h);
        fprintf(fp, "Properties=species:S:1:pos:R:3:velo:R:3:radius:R:1 Time=%.17g\n", f.time);
        for (uint32_t i = 0; i < f.n; i++) {
            double x = f.data[GF_POS][3 * i], y = f.data[GF_POS][3 * i + 1];
            if (!unwrapped) {
                x -= L * floor(x / L);
                y -= L * floor(y / L);
                if (x >= L) x = 0; /* -1e-17 wraps to L in rounding */
                if (y >= L) y = 0;
            }
            const double *vv = hv ? &f.data[GF_VEL][3 * i] : (const double[3]){0, 0, 0};
            fprintf(fp, "G %.9g %.9g %.9g %.9g %.9g %.9g %.6g\n", x, y, f.data[GF_POS][3 * i + 2], vv[0], vv[1], vv[2], rad);
        }
        for (uint32_t k = 0; k < ns; k++) fprintf(fp, "S %.9g %.9g 0 0 0 0 %.6g\n", xy[2 * k], xy[2 * k + 1], srad);
        if (ferror(fp)) break;
    }
    if (rc != GF_END && rc != GF_OK) {
        gt_output_abort(&out);
        gt_die_reader(r, rc);
    }
    gt_text_close(fp, &out);
    gf_reader_close(r);
    return 0;
}

/* ---- recover ----------------------------------------------------------- */

/* What recover kept, to say which frames it lost: the last kept frame before
 * each gap and the first after it. */
typedef struct {
    int have;
    double time;
    uint64_t step;
} kept_frame;

static void frame_id(const void *pl, double *time, uint64_t *step)
{
    /* a frame payload starts with f64 time, u64 step, little-endian (gframe(5)) */
    const unsigned char *p = pl;
    uint64_t t = 0, s = 0;
    for (int i = 7; i >= 0; i--) t = (t << 8) | p[i], s = (s << 8) | p[8 + i];
    memcpy(time, &t, 8);
    *step = s;
}

/* "after t = A s (step S) up to t = B s (step T): N frames" */
static void report_lost(const char *name, const kept_frame *before, const kept_frame *after, uint64_t spacing,
                        uint64_t declared_left, uint64_t skipped)
{
    char what[320] = "", more[160] = "";
    if (skipped)
        snprintf(more, sizeof more, ", %llu of them intact but delta-coded against lost ones (unreadable up to the "
                 "next key frame)", (unsigned long long)skipped);
    if (before->have && after->have && spacing && (after->step - before->step) % spacing == 0)
        snprintf(what, sizeof what, ": %llu frame%s at the stream's spacing of %llu steps%s",
                 (unsigned long long)((after->step - before->step) / spacing - 1),
                 (after->step - before->step) / spacing == 2 ? "" : "s", (unsigned long long)spacing, more);
    else if (!after->have && declared_left)
        snprintf(what, sizeof what, ": %llu frame%s by the end record%s", (unsigned long long)declared_left,
                 declared_left == 1 ? "" : "s", more);
    else
        snprintf(what, sizeof what, "%s", more);
    if (before->have && after->have)
        gt_warn("%s: frames lost: after t = %.9g s (step %llu) up to t = %.9g s (step %llu)%s", name, before->time,
                (unsigned long long)before->step, after->time, (unsigned long long)after->step, what);
    else if (after->have)
        gt_warn("%s: frames lost: every frame before t = %.9g s (step %llu)%s", name, after->time,
                (unsigned long long)after->step, what);
    else if (before->have)
        gt_warn("%s: frames lost: any after t = %.9g s (step %llu) to the end%s", name, before->time,
                (unsigned long long)before->step, what);
    else
        gt_warn("%s: frames lost: all of them", name);
}

/* The errors gf_reader_resync skips: damage in the bytes, not a failure to read them. */
static int damage(int rc)
{
    return rc == GF_ECRC || rc == GF_ETRUNC || rc == GF_EFORMAT || rc == GF_ELIMIT || rc == GF_EZLIB;
}

static int run_recover(gt_opts *o, int argc, char **argv)
{
    if (o->nargs != 1) gt_usage("recover reads exactly one stream file");
    if (!gt_str(o, "output")) gt_usage("recover needs -o FILE for the good part");
    const char *name = o->args[0];
    gf_reader *r = NULL;
    const char *paths[] = {name};
    int rc = gf_reader_open(&r, paths, 1);
    if (rc) {
        gt_warn_reader(r, rc);
        gt_die("%s: nothing to recover: the damage is in the stream's header, scene or substrate", name);
    }
    /* records are copied as they are: every block is inflated and its delta
     * chain followed, to know the frames that cannot be decoded after a
     * loss, but no value is decoded */
    gf_reader_want(r, 0);
    gf_reader_check(r, GF_CHECK_BLOCKS);
    gf_write_opts wo;
    gf_write_opts_default(&wo);
    gt_output out;
    gt_output_open(&out, gt_str(o, "output"), 1);
    gf_writer *w = open_writer(&out, gf_reader_scene(r), argc, argv, &wo);
    const double *xy;
    uint32_t ns = gf_reader_substrate(r, &xy);
    if (ns && (rc = gf_writer_put_substrate(w, ns, xy))) writer_failed(w, &out, rc);
    uint32_t type;
    const void *pl;
    uint64_t len, frames = 0, ckpts = 0, spacing = 0, lost_bytes = 0, gaps = 0;
    kept_frame last = {0}, before = {0};
    int in_gap = 0, damaged = 0;
    uint64_t skipped_before = 0;
    for (;;) {
        rc = gf_reader_next_raw(r, &type, &pl, &len);
        if (rc == GF_OK) {
            if (type != GF_REC_FRAME && type != GF_REC_CHECKPOINT) continue;
            int wrc = gf_writer_put_raw(w, type, pl, len);
            if (wrc) writer_failed(w, &out, wrc);
            ckpts += type == GF_REC_CHECKPOINT;
            if (type != GF_REC_FRAME) continue;
            kept_frame k = {1, 0, 0};
            frame_id(pl, &k.time, &k.step);
            if (in_gap) {
                gf_reader_stats st;
                gf_reader_get_stats(r, &st);
                report_lost(name, &before, &k, spacing, 0, st.skipped_frames - skipped_before);
                in_gap = 0;
            } else if (last.have && k.step > last.step && !spacing) {
                spacing = k.step - last.step;
            }
            last = k;
            frames++;
            continue;
        }
        if (rc == GF_END) break;
        /* a failure to read (memory, the system) is no damage to skip:
         * nothing is left behind as if it were the good part */
        if (!damage(rc)) {
            gf_writer_abandon(w);
            gt_output_abort(&out);
            gt_die_reader(r, rc);
        }
        /* damage: say where, skip to the next intact record */
        damaged = 1;
        gt_warn_reader(r, rc);
        uint64_t from = 0, to = 0;
        int src = gf_reader_resync(r, &from, &to);
        if (src != GF_OK && src != GF_END) {
            gf_writer_abandon(w);
            gt_output_abort(&out);
            gt_die_reader(r, src);
        }
        if (to > from)
            gt_warn("%s: lost bytes %llu to %llu (%llu bytes)%s", name, (unsigned long long)from,
                    (unsigned long long)to, (unsigned long long)(to - from),
                    src == GF_END ? ": nothing intact after them" : "; reading on at the next intact record");
        lost_bytes += to - from;
        gaps++;
        if (!in_gap) {
            gf_reader_stats st;
            gf_reader_get_stats(r, &st);
            before = last;
            skipped_before = st.skipped_frames;
        }
        in_gap = 1;
        if (src == GF_END) break;
    }
    gf_reader_stats st;
    gf_reader_get_stats(r, &st);
    if (in_gap) {
        kept_frame none = {0};
        report_lost(name, &before, &none, spacing, st.has_end && st.end_frames > frames ? st.end_frames - frames : 0,
                    st.skipped_frames - skipped_before);
    }
    if (damaged)
        gt_warn("%s: kept %llu frames and %llu checkpoints; %llu damaged range%s (%llu bytes) skipped%s", name,
                (unsigned long long)frames, (unsigned long long)ckpts, (unsigned long long)gaps, gaps == 1 ? "" : "s",
                (unsigned long long)lost_bytes, st.has_end ? "" : "; the stream had no intact end record");
    else
        gt_warn("%s: no damage found; copied %llu frames", name, (unsigned long long)frames);
    finish_writer(w, &out);
    gf_reader_close(r);
    return 0;
}

/* ---- main -------------------------------------------------------------- */

static const struct sub subs[] = {
    {"info", {"gframe info", "[FILE...]", "Show what a stream holds: scene, history, fields and encodings, frames, time span, sizes and compression.", info_params, 0}, run_info},
    {"verify", {"gframe verify", "[-q] [FILE...]", "Check every CRC, decode every frame and check the end record. Exit status 0 when the stream is sound, 1 when it is damaged or truncated.", verify_params, 0}, run_verify},
    {"cat", {"gframe cat", "[OPTION...] [FILE...]", "Concatenate streams (one trajectory), cut a time window, keep every k-th frame, drop fields, re-encode.", cat_params, 0}, run_cat},
    {"dump", {"gframe dump", "[OPTION...] [FILE...]", "Print frames as text columns 't id x y z vx vy vz wx wy wz' (or the substrate) for awk and gnuplot.", dump_params, 0}, run_dump},
    {"pack", {"gframe pack", "[OPTION...] [TEXT]", "Make a stream from text in the format gframe dump prints: '# key = value' scene lines, a '# columns:' line, then one line per grain per frame.", pack_params, 0}, run_pack},
    {"xyz", {"gframe xyz", "[OPTION...] [FILE...]", "Write extended XYZ (OVITO, VMD): species G for grains, S for scatterers.", xyz_params, 0}, run_xyz},
    {"recover", {"gframe recover", "-o OUT FILE", "Write every intact record of a damaged or truncated stream, before and after the damage, with a proper index and end record, and say which bytes and frames were lost.", recover_params, 0}, run_recover},
};

static void main_help(FILE *f)
{
    fprintf(f, "Usage: gframe COMMAND [OPTION...] [FILE...]\n\n"
               "Inspect, check, convert and repair granular frame streams (gframe(5)).\n%s\n\nCommands:\n",
            about_common);
    for (size_t i = 0; i < sizeof subs / sizeof *subs; i++) fprintf(f, "  %-9s %s\n", subs[i].name, subs[i].tool.about);
    fprintf(f, "\n'gframe COMMAND --help' shows a command's options.\n");
}

int main(int argc, char **argv)
{
    signal(SIGPIPE, SIG_IGN); /* a closed output is an error code, not a signal */
    gt_set_prog("gframe");
    if (argc < 2) {
        main_help(stderr);
        return GT_EXIT_USAGE;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        main_help(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("gframe (granular) %s, gframe format %d.%d\n", GT_VERSION, GF_VERSION_MAJOR, GF_VERSION_MINOR);
        return 0;
    }
    for (size_t i = 0; i < sizeof subs / sizeof *subs; i++)
        if (!strcmp(argv[1], subs[i].name)) {
            current = &subs[i];
            gt_opts o;
            gt_parse(&o, &subs[i].tool, argc - 1, argv + 1);
            int rc = subs[i].run(&o, argc, argv);
            gt_opts_free(&o);
            return rc;
        }
    gt_usage("unknown command '%s'", argv[1]);
}

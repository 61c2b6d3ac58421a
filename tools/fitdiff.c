/* fitdiff -- the diffusion coefficient from msd's tables: MSD = 4 D t.
 *
 * Reads msd(1) output (lag, MSD, its standard error, ...; '#' lines are
 * header) and fits MSD = 4 D t, or with --intercept MSD = 4 D t + c, over
 * the lags in [--from, --to] by weighted least squares (GSL's gsl_fit_wmul,
 * gsl_fit_wlinear; weights 1/stderr^2), and the log-log slope of MSD against
 * t over the same window (1 for Einstein diffusion; a warning when it is
 * far from 1).  Einstein's relation in 2D, as the paper uses it.
 *
 * The standard error of D, by what the input allows:
 *  - several files: independent realisations.  Their MSDs are averaged lag
 *    by lag (errors per lag from their spread) and the average is fitted;
 *    each file is also fitted with the same weights, and the spread of those
 *    D values gives the error (sd / sqrt(R)).  The fit is linear in the
 *    data, so the average's D is the mean of the files' D;
 *  - --per-grain FILE (msd --per-grain): each grain's MSD is fitted with the
 *    same weights, and the spread between grains gives the error;
 *  - otherwise the formal least-squares error, which treats the lags as
 *    independent.  They are not (neighbouring lags share origins), so it is
 *    an underestimate, often by a large factor: a note says so.
 *
 * Known limits: the table is parsed strictly (every number whole, rows of
 * one width, lags positive and increasing); the reduced chi-square also
 * treats the lags as independent, so for msd output it is far below 1 even
 * for a perfect model.
 */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>

#include "gframe.h"
#include "gtool.h"

static const gt_param params[] = {
    {"output", GT_STR, "-", "", "output text file", 'o'},
    {"from", GT_NUM, NULL, "s", "smallest lag of the fit window (default: the first row)", 0},
    {"to", GT_NUM, NULL, "s", "largest lag of the fit window (default: the last row)", 0},
    {"intercept", GT_FLAG, NULL, "", "fit MSD = 4 D t + c instead of MSD = 4 D t", 0},
    {"per-grain", GT_STR, NULL, "", "msd --per-grain table: the error of D from the spread between grains", 0},
    {"slope-tolerance", GT_NUM, "0.1", "", "warn when the log-log slope is farther than this from 1", 0},
    GT_MIXED_PARAM,
    {NULL}};

static const gt_tool tool = {
    "fitdiff", "[OPTION...] [FILE...]",
    "Fit MSD = 4 D t (or 4 D t + c) to msd tables by weighted least squares over a lag window, with the log-log "
    "slope. Several files are independent realisations: averaged, with errors from their spread. No file or '-' "
    "means standard input.",
    params, 0};

#define MIN_POINTS 3
#define LAG_REL 1e-9 /* lags of two tables are the same within this */

/* ---- reading tables --------------------------------------------------------- */

typedef struct {
    const char *name;  /* for messages */
    size_t rows, cols;
    double *v;         /* rows x cols */
    long *line;        /* line number of each row */
    gf_scene *scene;   /* "# scene:" and "# history:" lines, and the producer's command */
    char *producer;    /* "msd (granular 0.1.0)" */
    char *command;     /* the command line that made the table */
    char *columns;     /* its "# columns:" line, names with units */
    char *own_name;    /* name, when made here (a realisation of an ensemble table) */
    /* what identifies the table, for --per-grain (check_per_grain) */
    int per_grain;     /* it has msd --per-grain's "# per-grain:" line */
    char *inputs;      /* its "# input..." lines, joined */
    char *window, *dt, *grains; /* its "# window:", "# dt:", "# grains:" values */
    size_t history;    /* history lines of the trajectory (before the table's own command) */
} table;

static double cell(const table *t, size_t r, size_t c) { return t->v[r * t->cols + c]; }

/* A whole token as a number (nan and inf allowed here; callers check). */
static int parse_number(const char *s, double *v)
{
    char *end;
    errno = 0;
    double d = strtod(s, &end);
    if (end == s || *end) return -1;
    if (errno == ERANGE && isfinite(d) && d != 0) return -1; /* overflow; underflow to 0 or subnormal is fine */
    *v = d;
    return 0;
}

static char *keep(char *old, const char *v)
{
    free(old);
    char *s = strdup(v);
    if (!s) gt_die("out of memory");
    return s;
}

static void header_line(table *t, const char *line)
{
    if (!strncmp(line, "# per-grain:", 12)) t->per_grain = 1;
    else if (!strncmp(line, "# window: ", 10)) t->window = keep(t->window, line + 10);
    else if (!strncmp(line, "# dt: ", 6)) t->dt = keep(t->dt, line + 6);
    else if (!strncmp(line, "# grains: ", 10)) t->grains = keep(t->grains, line + 10);
    else if (!strncmp(line, "# input", 7)) {
        size_t a = t->inputs ? strlen(t->inputs) : 0, b = strlen(line);
        char *s = realloc(t->inputs, a + b + 2);
        if (!s) gt_die("out of memory");
        memcpy(s + a, line, b);
        s[a + b] = '\n';
        s[a + b + 1] = 0;
        t->inputs = s;
    }
    /* provenance travels: keep the trajectory's scene and history, and the
     * command that made this table as one more history line */
    if (!strncmp(line, "# scene: ", 9)) {
        const char *kv = line + 9, *eq = strstr(kv, " = ");
        if (!eq || eq == kv) return;
        char key[256];
        size_t len = (size_t)(eq - kv);
        if (len >= sizeof key) return;
        memcpy(key, kv, len);
        key[len] = 0;
        if (!gf_scene_get(t->scene, key)) gf_scene_set(t->scene, key, eq + 3);
    } else if (!strncmp(line, "# columns: ", 11) && !t->columns) {
        t->columns = strdup(line + 11);
        if (!t->columns) gt_die("out of memory");
    } else if (!strncmp(line, "# command: ", 11)) {
        free(t->command);
        t->command = strdup(line + 11);
        if (!t->command) gt_die("out of memory");
    } else if (t->producer == NULL && !strncmp(line, "# ", 2) && strstr(line, " (granular ")) {
        /* "# msd (granular 0.1.0)": the program and version of the table */
        t->producer = strdup(line + 2);
        if (!t->producer) gt_die("out of memory");
    } else if (!strncmp(line, "# history: ", 11)) {
        size_t len = strlen(line);
        char *h = malloc(len + 16);
        if (!h) gt_die("out of memory");
        snprintf(h, len + 16, "history: %s", line + 11);
        gf_scene_from_text(t->scene, h, strlen(h), NULL);
        free(h);
    }
}

static void read_table(table *t, const char *path)
{
    memset(t, 0, sizeof *t);
    int is_stdin = !strcmp(path, "-");
    t->name = is_stdin ? "(stdin)" : path;
    if (is_stdin && isatty(0)) gt_usage("no input: give an msd table or pipe one into standard input");
    FILE *f = is_stdin ? stdin : fopen(path, "r");
    if (!f) gt_die("%s: %s", path, strerror(errno));
    t->scene = gf_scene_new();
    if (!t->scene) gt_die("out of memory");
    char *line = NULL;
    size_t cap = 0, vcap = 0;
    ssize_t len;
    long lineno = 0;
    while ((len = getline(&line, &cap, f)) >= 0) {
        lineno++;
        if (lineno == 1 && len >= 4 && !memcmp(line, "\x89GFR", 4))
            gt_die("%s: a frame stream, not an msd table: pipe it through msd first (msd %s | fitdiff)", t->name,
                   is_stdin ? "FILE" : path);
        line[strcspn(line, "\r\n")] = 0;
        if (line[0] == '#') {
            header_line(t, line);
            continue;
        }
        if (line[strspn(line, " \t")] == 0) continue;
        size_t c = 0, base = t->rows * t->cols;
        for (char *save = NULL, *tok = strtok_r(line, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
            double v;
            if (parse_number(tok, &v)) gt_die("%s:%ld: '%s' is not a number", t->name, lineno, tok);
            if (t->rows > 0 && c >= t->cols)
                gt_die("%s:%ld: more than the %zu columns of line %ld", t->name, lineno, t->cols, t->line[0]);
            if (base + c + 1 > vcap) {
                vcap = vcap ? 2 * vcap : 256;
                t->v = realloc(t->v, vcap * sizeof *t->v);
                if (!t->v) gt_die("out of memory");
            }
            t->v[base + c++] = v;
        }
        if (t->rows == 0) t->cols = c;
        else if (c != t->cols)
            gt_die("%s:%ld: %zu columns where line %ld has %zu", t->name, lineno, c, t->line[0], t->cols);
        t->line = realloc(t->line, (t->rows + 1) * sizeof *t->line);
        if (!t->line) gt_die("out of memory");
        t->line[t->rows++] = lineno;
    }
    if (ferror(f)) gt_die("%s: %s", t->name, strerror(errno));
    free(line);
    t->history = gf_scene_history_count(t->scene);
    if (t->command) {
        /* the table's own making, after the trajectory's history */
        size_t hl = strlen(t->command) + (t->producer ? strlen(t->producer) : 0) + 32;
        char *h = malloc(hl);
        if (!h) gt_die("out of memory");
        snprintf(h, hl, "history: %s: %s", t->producer ? t->producer : "table", t->command);
        gf_scene_from_text(t->scene, h, strlen(h), NULL);
        free(h);
    }
    if (!is_stdin) fclose(f);
    if (t->rows == 0) gt_die("%s: no data rows (expected msd output: lag, MSD, stderr, samples)", t->name);
    for (size_t r = 0; r < t->rows; r++) {
        double lag = cell(t, r, 0);
        if (!isfinite(lag) || !(lag > 0)) gt_die("%s:%ld: lag %g: lags must be positive numbers", t->name, t->line[r], lag);
        if (r > 0 && !(lag > cell(t, r - 1, 0)))
            gt_die("%s:%ld: lag %.17g after %.17g: lags must increase", t->name, t->line[r], lag, cell(t, r - 1, 0));
    }
}

static void table_free(table *t)
{
    free(t->v);
    free(t->line);
    free(t->producer);
    free(t->command);
    free(t->columns);
    free(t->own_name);
    free(t->inputs);
    free(t->window);
    free(t->dt);
    free(t->grains);
    gf_scene_free(t->scene);
}

/* An msd --ensemble table carries each realisation's MSD and its error
 * (columns msd_r0[cm^2] stderr_r0[cm^2] msd_r1[cm^2] ...): split it into
 * one table per realisation, so that a pipe (msd --ensemble a b c | fitdiff)
 * gives what one table per realisation gives, the error of D from their
 * spread.  Returns the number of tables in *out (0: not such a table). */
static int split_ensemble(const table *t, table **out)
{
    if (!t->columns) return 0;
    char *copy = strdup(t->columns), *save = NULL;
    if (!copy) gt_die("out of memory");
    int c = 0, first = -1, K = 0;
    for (char *tok = strtok_r(copy, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save), c++) {
        char want[64];
        snprintf(want, sizeof want, "msd_r%d[cm^2]", K);
        if (!strcmp(tok, want)) {
            if (first < 0) first = c;
            if (c != first + 2 * K) break;
            K++;
        }
    }
    free(copy);
    if (K < 2 || (size_t)(first + 2 * K) > t->cols) return 0;
    table *v = calloc((size_t)K, sizeof *v);
    if (!v) gt_die("out of memory");
    for (int k = 0; k < K; k++) {
        v[k].rows = t->rows;
        v[k].cols = 3;
        v[k].v = malloc(t->rows * 3 * sizeof *v[k].v + 1);
        v[k].line = malloc(t->rows * sizeof *v[k].line + 1);
        v[k].scene = gf_scene_dup(t->scene);
        size_t nl = strlen(t->name) + 32;
        v[k].own_name = malloc(nl);
        if (!v[k].v || !v[k].line || !v[k].scene || !v[k].own_name) gt_die("out of memory");
        snprintf(v[k].own_name, nl, "%s realisation %d", t->name, k + 1);
        v[k].name = v[k].own_name;
        for (size_t r = 0; r < t->rows; r++) {
            v[k].v[3 * r] = cell(t, r, 0);
            v[k].v[3 * r + 1] = cell(t, r, (size_t)(first + 2 * k));
            v[k].v[3 * r + 2] = cell(t, r, (size_t)(first + 2 * k + 1));
            v[k].line[r] = t->line[r];
        }
    }
    *out = v;
    return K;
}

/* ---- the per-grain table --------------------------------------------------- */

static const char *or_none(const char *s) { return s ? s : "(none)"; }

static int differ(const char *a, const char *b) { return (a == NULL) != (b == NULL) || (a && strcmp(a, b)); }

/* --per-grain must be what msd --per-grain wrote in the same run as the
 * table fitted: a per-grain table (its "# per-grain:" line, columns
 * msd_g0 msd_g1 ...), of the same input (inputs, scene and trajectory
 * history), window and grains, with the same lags.  Any other table gives
 * a D-stderr that looks right and is not (the plain msd table read as one
 * gives "3 grains": lag, MSD, stderr and samples).  A table without any
 * header (made by hand) cannot be checked but for its lags: a note says so. */
static void check_per_grain(const table *pg, const table *t)
{
    if (!pg->producer && !pg->columns) {
        gt_warn("note: %s has no '#' header: it cannot be checked to be the per-grain table of %s, only its lags",
                pg->name, t->name);
        return;
    }
    if (!pg->per_grain)
        gt_die("%s: not a per-grain table (no '# per-grain:' line; columns %s): give the file that msd --per-grain "
               "FILE wrote with %s", pg->name, or_none(pg->columns), t->name);
    size_t K = pg->cols - 1, k = 0;
    char *copy = strdup(or_none(pg->columns)), *save = NULL;
    if (!copy) gt_die("out of memory");
    int good = 1;
    for (char *tok = strtok_r(copy, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save), k++) {
        if (k == 0) good &= !strcmp(tok, "lag[s]");
        else good &= !strncmp(tok, "msd_", 4) && strstr(tok, "g") && strstr(tok, "[cm^2]");
    }
    free(copy);
    if (!good || k != K + 1)
        gt_die("%s: columns '%s' do not name %zu data columns as lag[s] msd_g0[cm^2] ... (msd --per-grain)", pg->name,
               or_none(pg->columns), K);
    if (!t->producer && !t->columns) return; /* nothing to compare it with but the lags */
    const char *key = NULL;
    int same_hist = pg->history == t->history;
    for (size_t i = 0; same_hist && i < t->history; i++)
        same_hist = !strcmp(gf_scene_history(pg->scene, i), gf_scene_history(t->scene, i));
    int same_scene = gf_scene_same(pg->scene, t->scene, &key);
    if (!same_scene || differ(pg->inputs, t->inputs) || !same_hist) {
        if (!same_scene && key)
            gt_die("%s: not the per-grain table of %s: scene parameter '%s' is %s there, %s here", pg->name, t->name, key,
                   gf_scene_get(t->scene, key) ? gf_scene_get(t->scene, key) : "(absent)",
                   gf_scene_get(pg->scene, key) ? gf_scene_get(pg->scene, key) : "(absent)");
        gt_die("%s: not the per-grain table of %s: made from another input (its '# input' and '# history' lines "
               "differ)", pg->name, t->name);
    }
    if (differ(pg->window, t->window) || differ(pg->dt, t->dt))
        gt_die("%s: not the per-grain table of %s: window %s (frame interval %s s) where %s has %s (%s s)", pg->name,
               t->name, or_none(pg->window), or_none(pg->dt), t->name, or_none(t->window), or_none(t->dt));
    if (t->grains && pg->grains && strcmp(t->grains, pg->grains))
        gt_die("%s: not the per-grain table of %s: grains %s where %s has %s", pg->name, t->name, pg->grains, t->name,
               t->grains);
    if (pg->rows != t->rows)
        gt_die("%s: %zu lags where %s has %zu: not the per-grain table of this msd output", pg->name, pg->rows,
               t->name, t->rows);
    for (size_t r = 0; r < t->rows; r++)
        if (fabs(cell(pg, r, 0) - cell(t, r, 0)) > LAG_REL * cell(t, r, 0))
            gt_die("%s:%ld: lag %.17g where %s:%ld has %.17g: not the per-grain table of this msd output", pg->name,
                   pg->line[r], cell(pg, r, 0), t->name, t->line[r], cell(t, r, 0));
}

/* ---- fitting ---------------------------------------------------------------- */

typedef struct {
    double D, D_err, c, c_err, chi2, chi2_red;
} fit;

/* MSD = 4 D t (+ c) to y at x with weights w (NULL: unweighted). */
static fit fit_line(const double *x, const double *y, const double *w, size_t n, int intercept)
{
    fit f = {0};
    double c0 = 0, c1, cov00 = 0, cov01, cov11, chi2;
    int rc;
    if (intercept)
        rc = w ? gsl_fit_wlinear(x, 1, w, 1, y, 1, n, &c0, &c1, &cov00, &cov01, &cov11, &chi2)
               : gsl_fit_linear(x, 1, y, 1, n, &c0, &c1, &cov00, &cov01, &cov11, &chi2);
    else
        rc = w ? gsl_fit_wmul(x, 1, w, 1, y, 1, n, &c1, &cov11, &chi2) : gsl_fit_mul(x, 1, y, 1, n, &c1, &cov11, &chi2);
    if (rc) gt_die("the least-squares fit failed: %s", gsl_strerror(rc));
    f.D = c1 / 4;
    f.D_err = sqrt(cov11) / 4;
    f.c = c0;
    f.c_err = intercept ? sqrt(cov00) : 0;
    f.chi2 = chi2;
    f.chi2_red = w ? chi2 / (double)(n - (intercept ? 2 : 1)) : NAN;
    return f;
}

/* sd / sqrt(k) of k values */
static double spread_error(const double *v, size_t k)
{
    double mean = 0, m2 = 0;
    for (size_t i = 0; i < k; i++) {
        double d = v[i] - mean;
        mean += d / (double)(i + 1);
        m2 += d * (v[i] - mean);
    }
    return k > 1 ? sqrt(m2 / (double)(k - 1) / (double)k) : NAN;
}

int main(int argc, char **argv)
{
    signal(SIGPIPE, SIG_IGN);
    gsl_set_error_handler_off();
    gt_opts o;
    gt_parse(&o, &tool, argc, argv);
    int have_from = gt_str(&o, "from") != NULL, have_to = gt_str(&o, "to") != NULL;
    double from = have_from ? gt_num(&o, "from", -INFINITY, INFINITY) : -INFINITY;
    double to = have_to ? gt_num(&o, "to", -INFINITY, INFINITY) : INFINITY;
    if (from > to) gt_usage("--from %g is after --to %g", from, to);
    int intercept = gt_flag(&o, "intercept");
    double slope_tol = gt_num(&o, "slope-tolerance", 0, INFINITY);
    const char *pgpath = gt_str(&o, "per-grain");
    int R = o.nargs ? o.nargs : 1;
    if (pgpath && R > 1) gt_usage("--per-grain goes with one msd table, not %d", R);

    table *tb = calloc((size_t)R, sizeof *tb);
    if (!tb) gt_die("out of memory");
    for (int k = 0; k < R; k++) {
        read_table(&tb[k], o.nargs ? o.args[k] : "-");
        if (tb[k].cols < 2) gt_die("%s:%ld: one column: expected lag and MSD at least", tb[k].name, tb[k].line[0]);
    }
    /* the per-grain table first: a wrong one is refused for what it is */
    table pg = {0};
    if (pgpath) {
        read_table(&pg, pgpath);
        check_per_grain(&pg, &tb[0]);
    }
    table *parts = NULL;
    int nparts = R == 1 && !pgpath ? split_ensemble(&tb[0], &parts) : 0;
    if (nparts) {
        table_free(&tb[0]);
        free(tb);
        tb = parts;
        R = nparts;
    }
    /* several tables are realisations of one system: the same physics */
    if (gt_flag(&o, "mixed") && R < 2) gt_usage("--mixed goes with several tables (realisations)");
    gt_ensemble ens;
    gt_ensemble_init(&ens, NULL, R, gt_flag(&o, "mixed"));
    {
        const char **labels = calloc((size_t)R, sizeof *labels);
        if (!labels) gt_die("out of memory");
        for (int k = 0; k < R; k++) labels[k] = tb[k].name;
        gt_ensemble_labels(&ens, labels);
        free(labels);
    }
    for (int k = 0; k < R; k++) gt_ensemble_add(&ens, k, tb[k].scene);
    /* the window, in rows of the first table */
    size_t r0 = 0, r1;
    double slack_lo = fabs(from) * 1e-9, slack_hi = fabs(to) * 1e-9;
    while (r0 < tb[0].rows && cell(&tb[0], r0, 0) < from - slack_lo) r0++;
    r1 = r0;
    while (r1 < tb[0].rows && cell(&tb[0], r1, 0) <= to + slack_hi) r1++;
    size_t n = r1 - r0;
    if (n < MIN_POINTS)
        gt_die("the window [%g, %g] s holds %zu point%s of %s: a fit needs at least %d", have_from ? from : cell(&tb[0], 0, 0),
               have_to ? to : cell(&tb[0], tb[0].rows - 1, 0), n, n == 1 ? "" : "s", tb[0].name, MIN_POINTS);
    /* a window that reaches past the table is cut to it: say so (a table
     * from a shorter run than the window assumes), allowing half a lag */
    double lag0 = cell(&tb[0], r0, 0), lag1 = cell(&tb[0], r1 - 1, 0);
    double half_lag = 0.5 * (cell(&tb[0], r0 + 1, 0) - lag0);
    if ((have_to && r1 == tb[0].rows && lag1 < to - half_lag) || (have_from && r0 == 0 && lag0 > from + half_lag))
        gt_warn("note: the window [%g, %g] s reaches past the lags of %s (%g to %g s): fitted over [%g, %g] s",
                from, to, tb[0].name, cell(&tb[0], 0, 0), cell(&tb[0], tb[0].rows - 1, 0), lag0, lag1);
    /* the realisations must have the same lags over the window: start[k]
     * is the window's first row in table k */
    size_t *start = calloc((size_t)R, sizeof *start);
    if (!start) gt_die("out of memory");
    start[0] = r0;
    for (int k = 1; k < R; k++) {
        double first = cell(&tb[0], r0, 0);
        size_t s = 0;
        while (s < tb[k].rows && cell(&tb[k], s, 0) < first * (1 - LAG_REL)) s++;
        if (s + n > tb[k].rows)
            gt_die("%s: fewer rows than %s in the window [%.17g, %.17g] s: realisations must share their lags",
                   tb[k].name, tb[0].name, first, cell(&tb[0], r1 - 1, 0));
        for (size_t i = 0; i < n; i++) {
            double a = cell(&tb[0], r0 + i, 0), b = cell(&tb[k], s + i, 0);
            if (fabs(a - b) > LAG_REL * a)
                gt_die("%s:%ld: lag %.17g where %s:%ld has %.17g: realisations must share their lags", tb[k].name,
                       tb[k].line[s + i], b, tb[0].name, tb[0].line[r0 + i], a);
        }
        start[k] = s;
    }
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *w = malloc(n * sizeof *w),
           *yk = malloc(n * sizeof *yk), *Dk = malloc((size_t)R * sizeof *Dk), *ck = malloc((size_t)R * sizeof *ck);
    if (!x || !y || !w || !yk || !Dk || !ck) gt_die("out of memory");
    /* data: the average over realisations.  Weights from the tables' own
     * stderr columns (the error of the average: sqrt(sum err_k^2) / R), or,
     * when a table has none, from the spread of the realisations (R > 1) */
    int have_err = 1;
    for (int k = 0; k < R; k++) have_err &= tb[k].cols >= 3;
    int weighted = 1;
    for (size_t i = 0; i < n; i++) {
        x[i] = cell(&tb[0], r0 + i, 0);
        double mean = 0, m2 = 0, e2 = 0;
        for (int k = 0; k < R; k++) {
            size_t row = start[k] + i;
            double v = cell(&tb[k], row, 1);
            if (!isfinite(v)) gt_die("%s:%ld: MSD %g is not a finite number", tb[k].name, tb[k].line[row], v);
            double d = v - mean;
            mean += d / (k + 1);
            m2 += d * (v - mean);
            if (have_err) {
                double e = cell(&tb[k], row, 2);
                if (e < 0 || isinf(e))
                    gt_die("%s:%ld: stderr %g: must be a finite number >= 0 (or nan)", tb[k].name, tb[k].line[row], e);
                e2 += e * e;
            }
        }
        y[i] = mean;
        double err = have_err ? sqrt(e2) / R : R > 1 ? sqrt(m2 / (R - 1) / R) : NAN;
        if (!(err > 0)) weighted = 0; /* zero, nan or missing */
        w[i] = err > 0 ? 1 / (err * err) : 0;
    }
    const char *why_unweighted = !have_err && R == 1 ? "the table has no stderr column"
                                 : have_err ? "some stderr in the window is zero or nan"
                                            : "the realisations agree exactly at some lag";
    if (!weighted)
        gt_warn("no usable standard errors in the window (%s): unweighted fit, no chi-square", why_unweighted);
    const double *wp = weighted ? w : NULL;
    fit F = fit_line(x, y, wp, n, intercept);

    /* the error of D */
    const char *err_from;
    double D_err = F.D_err, c_err = F.c_err;
    char errbuf[160];
    size_t K = 0;
    if (R > 1) {
        for (int k = 0; k < R; k++) {
            for (size_t i = 0; i < n; i++) yk[i] = cell(&tb[k], start[k] + i, 1);
            fit g = fit_line(x, yk, wp, n, intercept);
            Dk[k] = g.D;
            ck[k] = g.c;
        }
        D_err = spread_error(Dk, (size_t)R);
        c_err = intercept ? spread_error(ck, (size_t)R) : 0;
        snprintf(errbuf, sizeof errbuf, "spread of the fits of the %d realisations (sd / sqrt(%d))", R, R);
        err_from = errbuf;
    } else if (pgpath) {
        if (pg.cols < 3) gt_die("%s: %zu columns: expected lag and at least two grains (msd --per-grain)", pg.name, pg.cols);
        size_t s = 0;
        while (s < pg.rows && fabs(cell(&pg, s, 0) - x[0]) > LAG_REL * x[0]) s++;
        if (s + n > pg.rows) gt_die("%s: the lags of the window (from %.17g s) are not all in it", pg.name, x[0]);
        for (size_t i = 0; i < n; i++)
            if (fabs(cell(&pg, s + i, 0) - x[i]) > LAG_REL * x[i])
                gt_die("%s:%ld: lag %.17g where %s:%ld has %.17g: not the per-grain table of this msd output", pg.name,
                       pg.line[s + i], cell(&pg, s + i, 0), tb[0].name, tb[0].line[r0 + i], x[i]);
        K = pg.cols - 1;
        double *DK = malloc(K * sizeof *DK), *cK = malloc(K * sizeof *cK);
        if (!DK || !cK) gt_die("out of memory");
        for (size_t j = 0; j < K; j++) {
            for (size_t i = 0; i < n; i++) {
                yk[i] = cell(&pg, s + i, 1 + j);
                if (!isfinite(yk[i])) gt_die("%s:%ld: MSD %g is not a finite number", pg.name, pg.line[s + i], yk[i]);
            }
            fit g = fit_line(x, yk, wp, n, intercept);
            DK[j] = g.D;
            cK[j] = g.c;
        }
        D_err = spread_error(DK, K);
        c_err = intercept ? spread_error(cK, K) : 0;
        snprintf(errbuf, sizeof errbuf, "spread of the fits of the %zu grains of %s (sd / sqrt(%zu))", K, pg.name, K);
        err_from = errbuf;
        free(DK);
        free(cK);
        table_free(&pg);
    } else {
        err_from = weighted ? "formal weighted least squares (treats lags as independent: an underestimate)"
                            : "formal least squares from the scatter about the line (lags treated as independent)";
        gt_warn("note: one realisation without --per-grain: D-stderr is the formal least-squares error, which "
                "ignores the correlation between lags and underestimates the uncertainty (give several "
                "realisations, or msd --per-grain FILE and --per-grain FILE here)");
    }

    /* the log-log slope over the window, unweighted */
    double slope = NAN;
    int positive = 1;
    for (size_t i = 0; i < n; i++) positive &= y[i] > 0;
    if (positive) {
        double *lx = malloc(n * sizeof *lx), *ly = malloc(n * sizeof *ly);
        if (!lx || !ly) gt_die("out of memory");
        for (size_t i = 0; i < n; i++) lx[i] = log(x[i]), ly[i] = log(y[i]);
        double c0, c1, c00, c01, c11, ss;
        if (gsl_fit_linear(lx, 1, ly, 1, n, &c0, &c1, &c00, &c01, &c11, &ss) == 0) slope = c1;
        free(lx);
        free(ly);
    } else {
        gt_warn("warning: an MSD in the window is not positive: no log-log slope");
    }
    if (isfinite(slope) && fabs(slope - 1) > slope_tol)
        gt_warn("warning: the log-log slope over the window is %.3g, far from 1: MSD = 4 D t does not describe "
                "these lags (not yet diffusive, or too few origins); choose another --from/--to",
                slope);

    gt_output out;
    FILE *fp = gt_text_open(gt_str(&o, "output"), &out);
    gt_ensemble_header(fp, argc, argv, &ens,
                    "D[cm^2/s] D_stderr[cm^2/s] intercept[cm^2] intercept_stderr[cm^2] chi2_reduced slope from[s] to[s] "
                    "points");
    fprintf(fp, "# model: %s\n", intercept ? "MSD = 4 D t + c" : "MSD = 4 D t");
    fprintf(fp, "# D: %.17g\n", F.D);
    fprintf(fp, "# D-stderr: %.17g\n", D_err);
    fprintf(fp, "# D-stderr-from: %s\n", err_from);
    fprintf(fp, "# D-formal-stderr: %.17g\n", F.D_err);
    fprintf(fp, "# intercept: %.17g%s\n", F.c, intercept ? "" : " (not fitted)");
    fprintf(fp, "# intercept-stderr: %.17g\n", c_err);
    fprintf(fp, "# chi2-reduced: %.17g\n", F.chi2_red);
    fprintf(fp, "# slope: %.17g\n", slope);
    fprintf(fp, "# window: %.17g %.17g\n", x[0], x[n - 1]);
    fprintf(fp, "# points: %zu\n", n);
    fprintf(fp, "# weights: %s\n", !weighted ? "none (unweighted)"
                                   : have_err ? (R > 1 ? "1/stderr^2, stderr = sqrt(sum of the tables' stderr^2) / R"
                                                       : "1/stderr^2 from the stderr column")
                                              : "1/stderr^2, stderr from the spread of the realisations");
    fprintf(fp, "# realisations: %d\n", R);
    fprintf(fp, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %zu\n", F.D, D_err, F.c, c_err, F.chi2_red, slope,
            x[0], x[n - 1], n);
    gt_text_close(fp, &out);
    gt_ensemble_free(&ens);
    for (int k = 0; k < R; k++) table_free(&tb[k]);
    free(tb), free(start);
    free(x), free(y), free(w), free(yk), free(Dk), free(ck);
    gt_opts_free(&o);
    return 0;
}

/* gt_lammps.c -- LAMMPS and LIGGGHTS text dumps (dump custom), read frame
 * by frame for gframe pack.
 *
 * The format, as LAMMPS writes it (checked against Debian's lammps, 29 Sep
 * 2021, and LIGGGHTS, which keeps it):
 *
 *   ITEM: TIMESTEP              the step
 *   ITEM: TIME                  (dump_modify time yes) the time, optional
 *   ITEM: UNITS                 (dump_modify units yes) the unit style, optional
 *   ITEM: NUMBER OF ATOMS       N
 *   ITEM: BOX BOUNDS pp pp ff   three lines "lo hi" (a triclinic box: "xy xz yz"
 *                               in the ITEM line and three numbers a line)
 *   ITEM: ATOMS id type x y z ... then N lines, in the order of the names
 *
 * Columns in any order; the ones used: id; positions xu yu zu (unwrapped),
 * x y z with image flags ix iy iz (unwrapped here), x y z alone (wrapped:
 * gframe pack checks), or the scaled xs ys zs / xsu ysu zsu; velocities
 * vx vy vz; angular velocities omegax omegay omegaz; radius or diameter.
 * Atoms in any order: sorted by id (dump_modify sort id is not needed).
 * The suite's units are LAMMPS's cgs (cm, s); another unit style named by
 * ITEM: UNITS is refused.  A dump that ends inside a frame is truncated,
 * reported as a stream would be.  Known limits: a fixed number of atoms
 * with the same ids in every frame, one box for the whole dump.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gtool.h"

struct gt_lammps {
    FILE *in;
    const char *name;
    char *line;
    size_t cap;
    long lineno;
    int pushed;         /* line holds a line not yet consumed */
    gt_lammps_frame fr;
    long *ids;          /* the first frame's ids, sorted */
    size_t nids;
    /* per row scratch */
    long *rid;
    double *rows;       /* N x ncol */
    size_t rowcap;
};

gt_lammps *gt_lammps_open(FILE *in, const char *name, const char *first_line)
{
    gt_lammps *d = calloc(1, sizeof *d);
    if (!d) gt_die("out of memory");
    d->in = in;
    d->name = name;
    if (first_line) {
        d->cap = strlen(first_line) + 1;
        d->line = malloc(d->cap);
        if (!d->line) gt_die("out of memory");
        memcpy(d->line, first_line, d->cap);
        d->pushed = 1;
        d->lineno = 1;
    }
    return d;
}

int gt_lammps_is_dump(const char *first_line) { return !strncmp(first_line, "ITEM: TIMESTEP", 14); }

void gt_lammps_close(gt_lammps *d)
{
    if (!d) return;
    free(d->line);
    free(d->fr.pos), free(d->fr.vel), free(d->fr.omega), free(d->fr.radius);
    free(d->fr.columns);
    free(d->ids), free(d->rid), free(d->rows);
    free(d);
}

/* The next line, without its newline; 0 at the end of the file. */
static int next_line(gt_lammps *d)
{
    if (d->pushed) {
        d->pushed = 0;
        d->line[strcspn(d->line, "\r\n")] = 0;
        return 1;
    }
    errno = 0;
    if (getline(&d->line, &d->cap, d->in) < 0) {
        if (ferror(d->in)) gt_die("%s: %s", d->name, strerror(errno));
        return 0;
    }
    d->lineno++;
    d->line[strcspn(d->line, "\r\n")] = 0;
    return 1;
}

static _Noreturn void truncated(gt_lammps *d, const char *what)
{
    gt_die("%s:%ld: truncated dump: it ends inside the frame of timestep %llu (%s): the frames before it are whole; "
           "cut the dump there (or pack a complete one)",
           d->name, d->lineno, (unsigned long long)d->fr.step, what);
}

static void need_line(gt_lammps *d, const char *what)
{
    if (!next_line(d)) truncated(d, what);
}

static double number(gt_lammps *d, const char *tok, const char *what)
{
    char *end;
    errno = 0;
    double v = strtod(tok, &end);
    if (end == tok || *end || errno == ERANGE || !isfinite(v))
        gt_die("%s:%ld: %s '%s' is not a finite number", d->name, d->lineno, what, tok);
    return v;
}

static int cmp_long(const void *a, const void *b)
{
    long x = *(const long *)a, y = *(const long *)b;
    return (x > y) - (x < y);
}

/* Columns of the ATOMS line: where each quantity is, -1 when absent. */
enum { C_ID, C_X, C_Y, C_Z, C_XU, C_YU, C_ZU, C_XS, C_YS, C_ZS, C_XSU, C_YSU, C_ZSU, C_IX, C_IY, C_IZ, C_VX, C_VY,
       C_VZ, C_WX, C_WY, C_WZ, C_RADIUS, C_DIAMETER, C_N };
static const char *const colname[C_N] = {"id", "x", "y", "z", "xu", "yu", "zu", "xs", "ys", "zs", "xsu", "ysu", "zsu",
                                         "ix", "iy", "iz", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "radius",
                                         "diameter"};

static int have3(const int *col, int a) { return col[a] >= 0 && col[a + 1] >= 0 && col[a + 2] >= 0; }

int gt_lammps_next(gt_lammps *d, gt_lammps_frame **out)
{
    gt_lammps_frame *f = &d->fr;
    /* skip blank lines between frames */
    int got;
    while ((got = next_line(d)) && d->line[strspn(d->line, " \t")] == 0) {}
    if (!got) return 1;
    if (strcmp(d->line, "ITEM: TIMESTEP"))
        gt_die("%s:%ld: expected 'ITEM: TIMESTEP', found '%.40s'", d->name, d->lineno, d->line);
    f->line = d->lineno;
    need_line(d, "no step after ITEM: TIMESTEP");
    {
        char *end;
        errno = 0;
        unsigned long long s = strtoull(d->line, &end, 10);
        if (end == d->line || *end || errno || d->line[0] == '-')
            gt_die("%s:%ld: timestep '%s' is not a whole number >= 0", d->name, d->lineno, d->line);
        f->step = s;
    }
    f->time = NAN;
    long natoms = -1;
    for (;;) {
        need_line(d, "its ITEM: ATOMS never comes");
        if (!strcmp(d->line, "ITEM: TIME")) {
            need_line(d, "no time after ITEM: TIME");
            f->time = number(d, d->line, "time");
        } else if (!strcmp(d->line, "ITEM: UNITS")) {
            need_line(d, "no unit style after ITEM: UNITS");
            if (strcmp(d->line, "cgs"))
                gt_die("%s:%ld: the dump is in LAMMPS units %s: the suite works in cm and s (units cgs): run LAMMPS "
                       "with units cgs, or convert the dump", d->name, d->lineno, d->line);
        } else if (!strcmp(d->line, "ITEM: NUMBER OF ATOMS")) {
            need_line(d, "no count after ITEM: NUMBER OF ATOMS");
            char *end;
            errno = 0;
            long v = strtol(d->line, &end, 10);
            if (end == d->line || *end || errno || v < 1 || v > (long)GF_MAX_PARTICLES)
                gt_die("%s:%ld: number of atoms '%s' is not a whole number in 1 .. %u", d->name, d->lineno, d->line,
                       GF_MAX_PARTICLES);
            natoms = v;
        } else if (!strncmp(d->line, "ITEM: BOX BOUNDS", 16)) {
            const char *b = d->line + 16;
            if (strstr(b, "xy") || strstr(b, "xz") || strstr(b, "yz"))
                gt_die("%s:%ld: a triclinic box ('%s'): gframe needs a square box, periodic in x and y", d->name,
                       d->lineno, d->line);
            char bx[3][8] = {"", "", ""};
            if (sscanf(b, " %7s %7s %7s", bx[0], bx[1], bx[2]) != 3)
                gt_die("%s:%ld: '%s': expected the boundary of x, y and z (as 'pp pp ff')", d->name, d->lineno,
                       d->line);
            for (int c = 0; c < 3; c++) {
                need_line(d, "its box bounds stop short");
                char *save = NULL, *t0 = strtok_r(d->line, " \t", &save), *t1 = strtok_r(NULL, " \t", &save);
                if (!t0 || !t1 || strtok_r(NULL, " \t", &save))
                    gt_die("%s:%ld: expected the box bounds 'lo hi' of %c", d->name, d->lineno, "xyz"[c]);
                f->lo[c] = number(d, t0, "box bound");
                f->hi[c] = number(d, t1, "box bound");
                if (!(f->hi[c] > f->lo[c]))
                    gt_die("%s:%ld: box bounds %g %g of %c: hi must exceed lo", d->name, d->lineno, f->lo[c], f->hi[c],
                           "xyz"[c]);
                memcpy(f->bounds[c], bx[c], sizeof f->bounds[c]);
            }
            for (int c = 0; c < 2; c++)
                if (strcmp(f->bounds[c], "pp"))
                    gt_die("%s:%ld: the box is not periodic in %c (boundary '%s'): gframe needs a box periodic in x "
                           "and y (boundary p p, any in z)", d->name, f->line, "xyz"[c], f->bounds[c]);
        } else if (!strncmp(d->line, "ITEM: ATOMS", 11)) {
            break;
        } else if (!strncmp(d->line, "ITEM:", 5)) {
            gt_die("%s:%ld: '%.60s': not an item of a LAMMPS dump custom frame", d->name, d->lineno, d->line);
        } else {
            gt_die("%s:%ld: '%.60s' where an ITEM: line was expected", d->name, d->lineno, d->line);
        }
    }
    if (natoms < 0) gt_die("%s:%ld: the frame of timestep %llu has no ITEM: NUMBER OF ATOMS", d->name, d->lineno,
                           (unsigned long long)f->step);
    if (!f->bounds[0][0]) gt_die("%s:%ld: the frame of timestep %llu has no ITEM: BOX BOUNDS", d->name, d->lineno,
                                 (unsigned long long)f->step);
    /* the columns */
    free(f->columns);
    if (!(f->columns = strdup(d->line + 11 + strspn(d->line + 11, " ")))) gt_die("out of memory");
    int col[C_N], ncol = 0;
    for (int k = 0; k < C_N; k++) col[k] = -1;
    {
        char *copy = strdup(f->columns), *save = NULL;
        if (!copy) gt_die("out of memory");
        for (char *t = strtok_r(copy, " \t", &save); t; t = strtok_r(NULL, " \t", &save), ncol++)
            for (int k = 0; k < C_N; k++)
                if (!strcmp(t, colname[k])) {
                    if (col[k] >= 0) gt_die("%s:%ld: column %s twice", d->name, d->lineno, t);
                    col[k] = ncol;
                }
        free(copy);
    }
    if (col[C_ID] < 0) gt_die("%s:%ld: no id column: dump custom ... id ... (atoms are matched by id)", d->name, d->lineno);
    int pos = have3(col, C_XU) ? C_XU : have3(col, C_XSU) ? C_XSU : have3(col, C_X) ? C_X : have3(col, C_XS) ? C_XS : -1;
    int scaled = pos == C_XS || pos == C_XSU;
    int images = (pos == C_X || pos == C_XS) && have3(col, C_IX);
    if (pos < 0) gt_die("%s:%ld: no positions: expected columns xu yu zu, or x y z (with ix iy iz), or xs ys zs", d->name,
                        d->lineno);
    f->wrapped = (pos == C_X || pos == C_XS) && !images;
    f->fields = GF_FIELD_BIT(GF_POS) | (have3(col, C_VX) ? GF_FIELD_BIT(GF_VEL) : 0) |
                (have3(col, C_WX) ? GF_FIELD_BIT(GF_OMEGA) : 0);
    int rad = col[C_RADIUS] >= 0 ? C_RADIUS : col[C_DIAMETER] >= 0 ? C_DIAMETER : -1;
    f->has_radius = rad >= 0;
    size_t n = (size_t)natoms;
    if (f->n && n != f->n)
        gt_die("%s:%ld: the frame of timestep %llu has %zu atoms, the first had %u: gframe keeps a fixed number",
               d->name, f->line, (unsigned long long)f->step, n, f->n);
    if (n > d->rowcap) {
        d->rows = realloc(d->rows, n * (size_t)ncol * sizeof *d->rows);
        d->rid = realloc(d->rid, n * sizeof *d->rid);
        f->pos = realloc(f->pos, 3 * n * sizeof *f->pos);
        f->vel = realloc(f->vel, 3 * n * sizeof *f->vel);
        f->omega = realloc(f->omega, 3 * n * sizeof *f->omega);
        f->radius = realloc(f->radius, n * sizeof *f->radius);
        if (!d->rows || !d->rid || !f->pos || !f->vel || !f->omega || !f->radius) gt_die("out of memory");
        d->rowcap = n;
    } else {
        double *r = realloc(d->rows, n * (size_t)ncol * sizeof *d->rows);
        if (!r) gt_die("out of memory");
        d->rows = r;
    }
    f->n = (uint32_t)n;
    /* the atoms, then sorted by id (an index sort of ids) */
    for (size_t a = 0; a < n; a++) {
        if (!next_line(d)) {
            char what[96];
            snprintf(what, sizeof what, "after %zu of its %zu atoms", a, n);
            truncated(d, what);
        }
        if (!strncmp(d->line, "ITEM:", 5)) {
            char what[96];
            snprintf(what, sizeof what, "%zu of its %zu atoms, then %s", a, n, d->line);
            truncated(d, what);
        }
        int c = 0;
        char *save = NULL;
        for (char *t = strtok_r(d->line, " \t", &save); t; t = strtok_r(NULL, " \t", &save), c++) {
            if (c >= ncol) gt_die("%s:%ld: more than the %d columns of the ATOMS line", d->name, d->lineno, ncol);
            d->rows[a * (size_t)ncol + (size_t)c] = number(d, t, colname[0]);
        }
        if (c != ncol) gt_die("%s:%ld: %d columns where the ATOMS line names %d", d->name, d->lineno, c, ncol);
        double id = d->rows[a * (size_t)ncol + (size_t)col[C_ID]];
        if (id != floor(id) || fabs(id) > 9e15) gt_die("%s:%ld: atom id %.17g is not a whole number", d->name, d->lineno, id);
        d->rid[a] = (long)id;
    }
    /* order: the rank of each id among the first frame's ids */
    if (!d->ids) {
        d->ids = malloc(n * sizeof *d->ids);
        if (!d->ids) gt_die("out of memory");
        memcpy(d->ids, d->rid, n * sizeof *d->ids);
        qsort(d->ids, n, sizeof *d->ids, cmp_long);
        for (size_t a = 1; a < n; a++)
            if (d->ids[a] == d->ids[a - 1])
                gt_die("%s: atom id %ld twice in the frame of timestep %llu", d->name, d->ids[a],
                       (unsigned long long)f->step);
        d->nids = n;
    }
    double L[3];
    for (int c = 0; c < 3; c++) L[c] = f->hi[c] - f->lo[c];
    unsigned char *seen = calloc(n, 1);
    if (!seen) gt_die("out of memory");
    for (size_t a = 0; a < n; a++) {
        long *hit = bsearch(&d->rid[a], d->ids, d->nids, sizeof *d->ids, cmp_long);
        if (!hit)
            gt_die("%s: atom id %ld in the frame of timestep %llu is not among the first frame's ids", d->name,
                   d->rid[a], (unsigned long long)f->step);
        size_t i = (size_t)(hit - d->ids);
        if (seen[i])
            gt_die("%s: atom id %ld twice in the frame of timestep %llu", d->name, d->rid[a], (unsigned long long)f->step);
        seen[i] = 1;
        const double *row = d->rows + a * (size_t)ncol;
        for (int c = 0; c < 3; c++) {
            double x = row[col[pos + c]];
            if (scaled) x = f->lo[c] + x * L[c];
            if (images) x += row[col[C_IX + c]] * L[c];
            /* the box's corner at the origin, as gframe's box [0, L) */
            if (c < 2) x -= f->lo[c];
            f->pos[3 * i + c] = x;
            f->vel[3 * i + c] = f->fields & GF_FIELD_BIT(GF_VEL) ? row[col[C_VX + c]] : 0;
            f->omega[3 * i + c] = f->fields & GF_FIELD_BIT(GF_OMEGA) ? row[col[C_WX + c]] : 0;
        }
        f->radius[i] = rad < 0 ? NAN : rad == C_RADIUS ? row[col[C_RADIUS]] : row[col[C_DIAMETER]] / 2;
    }
    free(seen);
    *out = f;
    return 0;
}

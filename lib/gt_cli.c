/* gt_cli.c -- the parameter table parser and the stream opening that every
 * granular program shares (see gtool.h for the contract; messages are in
 * gt_msg.c). */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "gtool.h"

int gt_parse_double(const char *s, double *v)
{
    if (!s || !*s) return -1;
    char *end;
    errno = 0;
    double d = strtod(s, &end);
    while (isspace((unsigned char)*end)) end++;
    if (end == s || *end || errno == ERANGE || !isfinite(d)) return -1;
    *v = d;
    return 0;
}

int gt_parse_long(const char *s, long *v)
{
    if (!s || !*s) return -1;
    char *end;
    errno = 0;
    long l = strtol(s, &end, 10);
    while (isspace((unsigned char)*end)) end++;
    if (end == s || *end || errno == ERANGE) return -1;
    *v = l;
    return 0;
}

static int nparams(const gt_tool *t)
{
    int n = 0;
    while (t->params[n].key) n++;
    return n;
}

static int same_key(const char *a, const char *b)
{
    for (; *a && *b; a++, b++) {
        char x = *a == '_' ? '-' : *a, y = *b == '_' ? '-' : *b;
        if (x != y) return 0;
    }
    return *a == *b;
}

static int find_param(const gt_tool *t, const char *key, size_t len)
{
    for (int i = 0; t->params[i].key; i++) {
        const char *k = t->params[i].key;
        if (strlen(k) != len) continue;
        char buf[128];
        if (len >= sizeof buf) continue;
        memcpy(buf, key, len);
        buf[len] = 0;
        if (same_key(k, buf)) return i;
    }
    return -1;
}

static void set_value(gt_opts *o, int i, const char *v, int level)
{
    free(o->value[i]);
    o->value[i] = strdup(v);
    if (!o->value[i]) gt_die("out of memory");
    o->given[i] = level;
}

void gt_help(const gt_tool *t, FILE *f)
{
    fprintf(f, "Usage: %s %s\n\n%s\n\nOptions:\n", t->prog, t->usage, t->about);
    for (int i = 0; t->params[i].key; i++) {
        const gt_param *p = &t->params[i];
        char lhs[96];
        const char *arg = p->kind == GT_FLAG ? "" : p->kind == GT_STR ? " TEXT" : p->kind == GT_INT ? " N" : " X";
        if (p->shortopt)
            snprintf(lhs, sizeof lhs, "  -%c, --%s%s", p->shortopt, p->key, arg);
        else
            snprintf(lhs, sizeof lhs, "      --%s%s", p->key, arg);
        fprintf(f, "%-28s %s", lhs, p->help);
        /* the default before the unit, as where the help text gives a
         * derived default itself: "(default 16) [cm]" */
        if (p->def && p->kind != GT_FLAG) fprintf(f, " (default %s)", p->def);
        if (p->unit && *p->unit) fprintf(f, " [%s]", p->unit);
        fputc('\n', f);
    }
    if (t->scene_option)
        fprintf(f, "%-28s %s\n", "      --scene FILE",
                "read `key = value` parameter lines from FILE (the command line wins)");
    fprintf(f, "%-28s %s\n%-28s %s\n", "  -h, --help", "show this help and exit", "      --version",
            "show the version and exit");
}

static void read_scene_file(gt_opts *o, const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f) gt_usage("cannot open scene file %s: %s", path, strerror(errno));
    char line[4096];
    int lineno = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        char *p = line;
        while (isspace((unsigned char)*p)) p++;
        if (!*p || *p == '#') continue;
        char *eq = strchr(p, '=');
        if (!eq) gt_usage("%s:%d: expected 'key = value'", path, lineno);
        char *ke = eq;
        while (ke > p && isspace((unsigned char)ke[-1])) ke--;
        char *v = eq + 1;
        while (isspace((unsigned char)*v)) v++;
        char *ve = v + strlen(v);
        while (ve > v && isspace((unsigned char)ve[-1])) ve--;
        *ve = 0;
        int i = find_param(o->tool, p, (size_t)(ke - p));
        if (i < 0) {
            *ke = 0;
            gt_usage("%s:%d: unknown parameter '%s'", path, lineno, p);
        }
        if (o->tool->params[i].kind == GT_FLAG && !*v) v = "1";
        /* the command line wins: only fill what it did not give */
        if (o->given[i] < 2) set_value(o, i, v, 1);
    }
    if (ferror(f)) gt_usage("cannot read scene file %s: %s", path, strerror(errno));
    fclose(f);
}

void gt_parse(gt_opts *o, const gt_tool *t, int argc, char **argv)
{
    gt_set_prog(t->prog);
    int n = nparams(t);
    memset(o, 0, sizeof *o);
    o->tool = t;
    o->value = calloc((size_t)n + 1, sizeof *o->value);
    o->given = calloc((size_t)n + 1, sizeof *o->given);
    o->args = calloc((size_t)argc + 1, sizeof *o->args);
    if (!o->value || !o->given || !o->args) gt_die("out of memory");
    for (int i = 0; i < n; i++)
        if (t->params[i].def) set_value(o, i, t->params[i].def, 0);
    const char *scene = NULL;
    int only_args = 0;
    for (int a = 1; a < argc; a++) {
        char *s = argv[a];
        if (only_args || s[0] != '-' || !strcmp(s, "-")) {
            o->args[o->nargs++] = s;
            continue;
        }
        if (!strcmp(s, "--")) {
            only_args = 1;
            continue;
        }
        if (!strcmp(s, "-h") || !strcmp(s, "--help")) {
            gt_help(t, stdout);
            exit(GT_EXIT_OK);
        }
        if (!strcmp(s, "--version")) {
            printf("%s (granular) %s, gframe format %d.%d\n", t->prog, GT_VERSION, GF_VERSION_MAJOR,
                   GF_VERSION_MINOR);
            exit(GT_EXIT_OK);
        }
        int i = -1;
        const char *val = NULL;
        if (s[1] == '-') {
            const char *k = s + 2, *eq = strchr(k, '=');
            size_t len = eq ? (size_t)(eq - k) : strlen(k);
            if (t->scene_option && len == 5 && !strncmp(k, "scene", 5)) {
                if (eq) scene = eq + 1;
                else if (a + 1 < argc) scene = argv[++a];
                else gt_usage("option '--scene' needs a file");
                continue;
            }
            i = find_param(t, k, len);
            if (i < 0) gt_usage("unknown option '%.*s'", (int)(len + 2), s);
            if (eq) val = eq + 1;
        } else {
            if (s[2]) {
                /* -oFILE */
                for (int j = 0; j < n; j++)
                    if (t->params[j].shortopt == s[1]) i = j;
                if (i < 0) gt_usage("unknown option '-%c'", s[1]);
                if (t->params[i].kind == GT_FLAG) gt_usage("option '-%c' takes no argument", s[1]);
                val = s + 2;
            } else {
                for (int j = 0; j < n; j++)
                    if (t->params[j].shortopt == s[1]) i = j;
                if (i < 0) gt_usage("unknown option '%s'", s);
            }
        }
        const gt_param *p = &t->params[i];
        if (p->kind == GT_FLAG) {
            if (val) gt_usage("option '--%s' takes no argument", p->key);
            set_value(o, i, "1", 2);
            continue;
        }
        if (!val) {
            if (a + 1 >= argc) gt_usage("option '--%s' needs a value", p->key);
            val = argv[++a];
        }
        set_value(o, i, val, 2);
    }
    if (scene) read_scene_file(o, scene);
}

void gt_opts_free(gt_opts *o)
{
    int n = nparams(o->tool);
    for (int i = 0; i < n; i++) free(o->value[i]);
    free(o->value);
    free(o->given);
    free(o->args);
}

static int must_find(const gt_opts *o, const char *key)
{
    int i = find_param(o->tool, key, strlen(key));
    if (i < 0) {
        gt_warn("internal error: no parameter '%s'", key);
        abort();
    }
    return i;
}

const char *gt_str(const gt_opts *o, const char *key) { return o->value[must_find(o, key)]; }
int gt_given(const gt_opts *o, const char *key) { return o->given[must_find(o, key)]; }

int gt_flag(const gt_opts *o, const char *key)
{
    const char *v = o->value[must_find(o, key)];
    if (!v) return 0;
    if (!strcmp(v, "1") || !strcmp(v, "yes") || !strcmp(v, "true") || !strcmp(v, "on")) return 1;
    if (!strcmp(v, "0") || !strcmp(v, "no") || !strcmp(v, "false") || !strcmp(v, "off")) return 0;
    gt_usage("option '--%s' is a switch: use yes or no, not '%s'", key, v);
}

double gt_num(const gt_opts *o, const char *key, double lo, double hi)
{
    const char *v = o->value[must_find(o, key)];
    double d;
    if (!v) gt_usage("option '--%s' is required", key);
    if (gt_parse_double(v, &d)) gt_usage("option '--%s': '%s' is not a number", key, v);
    if (d < lo || d > hi) gt_usage("option '--%s': %s is out of range [%g, %g]", key, v, lo, hi);
    return d;
}

long gt_int(const gt_opts *o, const char *key, long lo, long hi)
{
    const char *v = o->value[must_find(o, key)];
    long l;
    if (!v) gt_usage("option '--%s' is required", key);
    if (gt_parse_long(v, &l)) gt_usage("option '--%s': '%s' is not an integer", key, v);
    if (l < lo || l > hi) gt_usage("option '--%s': %s is out of range [%ld, %ld]", key, v, lo, hi);
    return l;
}

/* The temporary file of the output being written, removed at exit unless it
 * was committed: a gt_die between gt_output_open and gt_output_commit must
 * not leave a half-written file behind. */
static const char *pending_tmp;
static int pending_fd = -1;

static void remove_pending(void)
{
    /* only while it is still ours (the lock is held through pending_fd) */
    struct stat a, b;
    if (pending_tmp && pending_fd >= 0 && !fstat(pending_fd, &a) && !lstat(pending_tmp, &b) &&
        a.st_ino == b.st_ino && a.st_dev == b.st_dev)
        unlink(pending_tmp);
}

static int isatty_path(const char *path)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
    int t = fd >= 0 && isatty(fd);
    if (fd >= 0) close(fd);
    return t;
}

/* Is fd still the file named path? */
static int still_named(int fd, const char *path)
{
    struct stat a, b;
    return !fstat(fd, &a) && !lstat(path, &b) && a.st_ino == b.st_ino && a.st_dev == b.st_dev;
}

void gt_output_open(gt_output *out, const char *path, int binary)
{
    memset(out, 0, sizeof *out);
    out->binary = binary;
    out->lockfd = -1;
    if (!path || !strcmp(path, "-")) {
        if (binary && isatty(1))
            gt_usage("refusing to write a binary stream to a terminal (use -o FILE or a pipe)");
        out->fd = 1;
        return;
    }
    out->path = strdup(path);
    if (!out->path) gt_die("out of memory");
    /* A device or a fifo (/dev/null, a named pipe) is written as it is: a
     * temporary file renamed over it would replace it. */
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        if (S_ISDIR(st.st_mode)) gt_die("%s: %s", path, strerror(EISDIR));
        if (binary && isatty_path(path))
            gt_usage("refusing to write a binary stream to a terminal (use -o FILE or a pipe)");
        out->fd = open(path, O_WRONLY);
        if (out->fd < 0) gt_die("cannot open %s: %s", path, strerror(errno));
        return;
    }
    /* An existing file: replaced only if it could be written in place (a
     * read-only output is refused, as gransim refuses it), and locked, so
     * that a second writer of it stops at once. */
    int fd = open(path, O_WRONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0 && errno != ENOENT)
        gt_die("%s: %s%s", path, strerror(errno),
               errno == EACCES || errno == EPERM || errno == EROFS ? " (a file that cannot be written is not replaced)"
                                                                    : "");
    mode_t mask = umask(0);
    umask(mask);
    mode_t mode = 0666 & ~mask;
    if (fd >= 0) {
        gt_lock_or_die(fd, path);
        out->lockfd = fd;
        struct stat old;
        if (!fstat(fd, &old)) mode = old.st_mode & 07777; /* replaced, it keeps its mode */
    }
    size_t len = strlen(path) + 8;
    out->tmp = malloc(len);
    if (!out->tmp) gt_die("out of memory");
    snprintf(out->tmp, len, "%s.tmp", path);
    for (;;) {
        out->fd = open(out->tmp, O_RDWR | O_CREAT | O_NOFOLLOW | O_NOCTTY | O_CLOEXEC, 0666);
        if (out->fd < 0) gt_die("cannot create %s: %s", out->tmp, strerror(errno));
        gt_lock_or_die(out->fd, path);
        if (still_named(out->fd, out->tmp)) break;
        close(out->fd); /* renamed into place by the writer before us: a new one */
    }
    if (ftruncate(out->fd, 0)) gt_die("cannot create %s: %s", out->tmp, strerror(errno));
    static int registered;
    if (!registered && !atexit(remove_pending)) registered = 1;
    pending_tmp = out->tmp;
    pending_fd = out->fd;
    fchmod(out->fd, mode); /* a left-over temporary file may have had another mode */
}

const char *gt_output_name(const gt_output *out) { return out->path ? out->path : "(stdout)"; }

static void release_lock(gt_output *out)
{
    if (out->lockfd >= 0) close(out->lockfd);
    out->lockfd = -1;
}

void gt_output_commit(gt_output *out)
{
    if (!out->path) return;
    if (!out->tmp) { /* a device, written in place */
        if (close(out->fd)) gt_die("%s: %s", out->path, strerror(errno));
        out->fd = -1;
        free(out->path);
        out->path = NULL;
        return;
    }
    if (fsync(out->fd) && errno != EINVAL) {
        int e = errno;
        gt_output_abort(out);
        gt_die("%s: %s", out->path, strerror(e));
    }
    /* keep the lock (a duplicate of the descriptor) until the file is in place */
    int keep = dup(out->fd);
    if (close(out->fd)) {
        int e = errno;
        out->fd = keep;
        gt_output_abort(out);
        gt_die("%s: %s", out->path, strerror(e));
    }
    out->fd = keep;
    if (rename(out->tmp, out->path)) {
        int e = errno;
        gt_output_abort(out);
        gt_die("cannot move output into place as %s: %s", out->path, strerror(e));
    }
    if (pending_tmp == out->tmp) pending_tmp = NULL, pending_fd = -1;
    if (out->fd >= 0) close(out->fd);
    out->fd = -1;
    release_lock(out);
    free(out->tmp);
    free(out->path);
    out->tmp = out->path = NULL;
}

void gt_output_abort(gt_output *out)
{
    if (!out->path) return;
    if (out->tmp && out->fd >= 0 && still_named(out->fd, out->tmp)) unlink(out->tmp);
    if (out->fd >= 0) close(out->fd);
    out->fd = -1;
    if (pending_tmp == out->tmp) pending_tmp = NULL, pending_fd = -1;
    free(out->tmp);
    out->tmp = NULL;
    release_lock(out);
    /* out->path stays, for the message that follows */
}

void gt_output_fail(gt_output *out, int rc)
{
    int e = errno;
    gt_output_abort(out);
    if (rc == GF_EPIPE) exit(GT_EXIT_OK); /* our reader stopped early: end quietly */
    gt_die("%s: %s%s%s", gt_output_name(out), gf_strerror(rc), rc == GF_ESYS ? ": " : "", rc == GF_ESYS ? strerror(e) : "");
}

FILE *gt_text_open(const char *path, gt_output *out)
{
    gt_output_open(out, path, 0);
    FILE *f = out->path ? fdopen(out->fd, "w") : stdout;
    if (!f) gt_die("%s: %s", path, strerror(errno));
    return f;
}

void gt_text_close(FILE *f, gt_output *out)
{
    if (!out->path) {
        gt_close_stdout();
        return;
    }
    if (fflush(f) || ferror(f)) {
        int e = errno;
        int keep = dup(out->fd);
        fclose(f); /* closes out->fd: keep a duplicate, so that the abort knows the file */
        out->fd = keep;
        gt_output_abort(out);
        gt_die("%s: %s", out->path, strerror(e));
    }
    int fd = dup(out->fd);
    fclose(f); /* closes out->fd; keep a duplicate for the commit's fsync */
    out->fd = fd;
    gt_output_commit(out);
}

void gt_close_stdout(void)
{
    if (fflush(stdout) || ferror(stdout)) {
        if (errno == EPIPE) exit(GT_EXIT_OK);
        gt_die("write error on standard output: %s", strerror(errno));
    }
    if (fclose(stdout) && errno != EPIPE) gt_die("write error on standard output: %s", strerror(errno));
}

gf_reader *gt_open_inputs(char **paths, int npaths)
{
    static const char *dash[] = {"-"};
    const char *const *p = npaths ? (const char *const *)paths : dash;
    size_t n = npaths ? (size_t)npaths : 1;
    if (n == 1 && !strcmp(p[0], "-") && isatty(0))
        gt_usage("no input: give a stream file or pipe one into standard input");
    gf_reader *r = NULL;
    int rc = gf_reader_open(&r, p, n);
    if (rc) {
        if (!r) gt_die("%s", gf_strerror(rc));
        gt_die_reader(r, rc);
    }
    return r;
}

void gt_write_opts(const gt_opts *o, gf_write_opts *w)
{
    gf_write_opts_default(w);
    if (find_param(o->tool, "encoding", 8) >= 0 && gt_str(o, "encoding")) {
        const char *e = gt_str(o, "encoding");
        /* "quant" for all fields, or per field "pos=quant,vel=f32" */
        const char *p = e;
        while (p && *p) {
            const char *c = strchr(p, ',');
            size_t len = c ? (size_t)(c - p) : strlen(p);
            char item[64];
            if (len >= sizeof item) gt_usage("option '--encoding': '%s' is too long", e);
            memcpy(item, p, len);
            item[len] = 0;
            char *eq = strchr(item, '=');
            if (eq) {
                *eq = 0;
                int f = gf_field_from_name(item), enc = gf_encoding_from_name(eq + 1);
                if (f < 0 || enc < 0) gt_usage("option '--encoding': bad item '%.*s'", (int)len, p);
                w->encoding[f] = enc;
            } else {
                int enc = gf_encoding_from_name(item);
                if (enc < 0) gt_usage("option '--encoding': unknown encoding '%s' (f64, f32 or quant)", item);
                for (int f = 0; f < GF_NFIELDS; f++) w->encoding[f] = enc;
            }
            p = c ? c + 1 : NULL;
        }
    }
    static const char *const qkeys[GF_NFIELDS] = {"quantum-pos", "quantum-vel", "quantum-omega"};
    for (int f = 0; f < GF_NFIELDS; f++)
        if (find_param(o->tool, qkeys[f], strlen(qkeys[f])) >= 0 && gt_str(o, qkeys[f]))
            w->quantum[f] = gt_num(o, qkeys[f], 1e-300, 1e6);
    if (find_param(o->tool, "key-interval", 12) >= 0)
        w->key_interval = (unsigned)gt_int(o, "key-interval", 1, 1000000);
    if (find_param(o->tool, "level", 5) >= 0) w->level = (int)gt_int(o, "level", 1, 9);
}

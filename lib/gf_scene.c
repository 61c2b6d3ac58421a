/* gf_scene.c -- the scene: parameters as `key = value` text plus history.
 *
 * Kept as text because a scene must be readable by a person a year later with
 * nothing but `gframe info`, and because scene files, the scene record and
 * `gframe dump` headers then share one syntax.  Order is kept as set, so a
 * stream's scene reads in the order its producer declared its parameters;
 * keys are found through a hash table beside the ordered arrays, so that
 * parsing, copying and comparing scenes take time linear in their keys
 * (a scene record may hold hundreds of thousands: gframe(5) bounds its text,
 * not its keys).
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "gf_internal.h"

struct gf_scene {
    char **keys, **values;
    size_t n, cap;
    size_t *slot, nslot;    /* open addressing: key index + 1, 0 empty; nslot a power of two */
    char **history;
    size_t nhist, caphist;
};

gf_scene *gf_scene_new(void) { return calloc(1, sizeof(gf_scene)); }

void gf_scene_free(gf_scene *s)
{
    if (!s) return;
    for (size_t i = 0; i < s->n; i++) {
        free(s->keys[i]);
        free(s->values[i]);
    }
    for (size_t i = 0; i < s->nhist; i++) free(s->history[i]);
    free(s->keys);
    free(s->values);
    free(s->slot);
    free(s->history);
    free(s);
}

static int key_ok(const char *k)
{
    if (!*k) return 0;
    for (; *k; k++)
        if (!isalnum((unsigned char)*k) && *k != '_' && *k != '-' && *k != '.') return 0;
    return 1;
}

/* Canonical key: '_' becomes '-'. */
static char *canon(const char *k)
{
    char *c = strdup(k);
    if (c)
        for (char *p = c; *p; p++)
            if (*p == '_') *p = '-';
    return c;
}

/* FNV-1a: keys are short and few collide. */
static size_t hash(const char *k)
{
    uint64_t h = 1469598103934665603u;
    for (; *k; k++) h = (h ^ (unsigned char)*k) * 1099511628211u;
    return (size_t)(h ^ (h >> 29));
}

static long find(const gf_scene *s, const char *canon_key)
{
    if (!s->nslot) return -1;
    for (size_t j = hash(canon_key) & (s->nslot - 1);; j = (j + 1) & (s->nslot - 1)) {
        size_t v = s->slot[j];
        if (!v) return -1;
        if (!strcmp(s->keys[v - 1], canon_key)) return (long)(v - 1);
    }
}

static void place(gf_scene *s, size_t i)
{
    size_t j = hash(s->keys[i]) & (s->nslot - 1);
    while (s->slot[j]) j = (j + 1) & (s->nslot - 1);
    s->slot[j] = i + 1;
}

/* Room in the table for one more key: at most half full. */
static int table_room(gf_scene *s)
{
    if (2 * (s->n + 1) <= s->nslot) return GF_OK;
    size_t ns = s->nslot ? 2 * s->nslot : 64;
    size_t *t = calloc(ns, sizeof *t);
    if (!t) return GF_ENOMEM;
    free(s->slot);
    s->slot = t;
    s->nslot = ns;
    for (size_t i = 0; i < s->n; i++) place(s, i);
    return GF_OK;
}

int gf_scene_set(gf_scene *s, const char *key, const char *value)
{
    if (!s || !key || !value || !key_ok(key) || strchr(value, '\n') || strchr(value, '\r'))
        return GF_EINVAL;
    char *k = canon(key), *v = strdup(value);
    if (!k || !v) {
        free(k);
        free(v);
        return GF_ENOMEM;
    }
    long i = find(s, k);
    if (i >= 0) {
        free(k);
        free(s->values[i]);
        s->values[i] = v;
        return GF_OK;
    }
    if (s->n == s->cap) {
        size_t c = s->cap ? 2 * s->cap : 16;
        char **nk = realloc(s->keys, c * sizeof *nk);
        if (nk) s->keys = nk;
        char **nv = nk ? realloc(s->values, c * sizeof *nv) : NULL;
        if (nv) s->values = nv;
        if (!nk || !nv) {
            free(k);
            free(v);
            return GF_ENOMEM;
        }
        s->cap = c;
    }
    if (table_room(s)) {
        free(k);
        free(v);
        return GF_ENOMEM;
    }
    s->keys[s->n] = k;
    s->values[s->n] = v;
    place(s, s->n);
    s->n++;
    return GF_OK;
}

int gf_scene_set_double(gf_scene *s, const char *key, double value)
{
    char buf[40];
    if (value == floor(value) && fabs(value) < 1e15) {
        snprintf(buf, sizeof buf, "%.0f", value); /* integers as integers: 252, not 2.5e+02 */
        return gf_scene_set(s, key, buf);
    }
    snprintf(buf, sizeof buf, "%.17g", value);
    /* Prefer the shortest form that reads back exactly: 0.44, not 0.44000000000000000 */
    for (int p = 1; p <= 17; p++) {
        char t[40];
        snprintf(t, sizeof t, "%.*g", p, value);
        if (strtod(t, NULL) == value) {
            memcpy(buf, t, sizeof t);
            break;
        }
    }
    return gf_scene_set(s, key, buf);
}

const char *gf_scene_get(const gf_scene *s, const char *key)
{
    char *k = canon(key);
    if (!k) return NULL;
    long i = find(s, k);
    free(k);
    return i >= 0 ? s->values[i] : NULL;
}

int gf_scene_get_double(const gf_scene *s, const char *key, double *value)
{
    const char *v = gf_scene_get(s, key);
    if (!v) return GF_END;
    char *end;
    errno = 0;
    double d = strtod(v, &end);
    while (isspace((unsigned char)*end)) end++;
    if (end == v || *end || errno == ERANGE || !isfinite(d)) return GF_EFORMAT;
    *value = d;
    return GF_OK;
}

size_t gf_scene_count(const gf_scene *s) { return s->n; }
const char *gf_scene_key(const gf_scene *s, size_t i) { return i < s->n ? s->keys[i] : NULL; }
const char *gf_scene_value(const gf_scene *s, size_t i) { return i < s->n ? s->values[i] : NULL; }
size_t gf_scene_history_count(const gf_scene *s) { return s->nhist; }
const char *gf_scene_history(const gf_scene *s, size_t i) { return i < s->nhist ? s->history[i] : NULL; }

static int add_history_line(gf_scene *s, char *line)
{
    if (s->nhist == s->caphist) {
        size_t c = s->caphist ? 2 * s->caphist : 8;
        char **h = realloc(s->history, c * sizeof *h);
        if (!h) return GF_ENOMEM;
        s->history = h;
        s->caphist = c;
    }
    s->history[s->nhist++] = line;
    return GF_OK;
}

int gf_scene_add_history(gf_scene *s, const char *prog, const char *version, int argc,
                         char *const argv[])
{
    char when[32];
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tm);
    gf_i_buf b = {0};
    char head[256];
    int hn = snprintf(head, sizeof head, "%s %s %s:", prog, version, when);
    if (hn < 0 || (size_t)hn >= sizeof head) return GF_EINVAL;
    int rc = gf_i_buf_append(&b, head, (size_t)hn);
    for (int i = 0; i < argc && !rc; i++) {
        rc = gf_i_buf_append(&b, " ", 1);
        /* newlines inside an argument would break the one-line rule */
        for (const char *p = argv[i]; *p && !rc; p++) {
            char c = (*p == '\n' || *p == '\r') ? ' ' : *p;
            rc = gf_i_buf_append(&b, &c, 1);
        }
    }
    if (!rc) rc = gf_i_buf_append(&b, "", 1);
    if (!rc) rc = add_history_line(s, (char *)b.data);
    if (rc) gf_i_buf_free(&b);
    return rc;
}

gf_scene *gf_scene_dup(const gf_scene *s)
{
    gf_scene *d = gf_scene_new();
    if (!d) return NULL;
    for (size_t i = 0; i < s->n; i++)
        if (gf_scene_set(d, s->keys[i], s->values[i])) goto fail;
    for (size_t i = 0; i < s->nhist; i++) {
        char *h = strdup(s->history[i]);
        if (!h || add_history_line(d, h)) {
            free(h);
            goto fail;
        }
    }
    return d;
fail:
    gf_scene_free(d);
    return NULL;
}

static int skipped(const char *const *skip, const char *k)
{
    for (; skip && *skip; skip++)
        if (!strcmp(*skip, k)) return 1;
    return 0;
}

int gf_scene_same_except(const gf_scene *a, const gf_scene *b, const char *const *skip, const char **key)
{
    for (size_t i = 0; i < a->n; i++) {
        if (skipped(skip, a->keys[i])) continue;
        long j = find(b, a->keys[i]);
        if (j < 0 || strcmp(a->values[i], b->values[j])) {
            if (key) *key = a->keys[i];
            return 0;
        }
    }
    for (size_t j = 0; j < b->n; j++)
        if (!skipped(skip, b->keys[j]) && find(a, b->keys[j]) < 0) {
            if (key) *key = b->keys[j];
            return 0;
        }
    return 1;
}

int gf_scene_same(const gf_scene *a, const gf_scene *b, const char **key) { return gf_scene_same_except(a, b, NULL, key); }

char *gf_scene_to_text(const gf_scene *s, size_t *len)
{
    gf_i_buf b = {0};
    int rc = 0;
    for (size_t i = 0; i < s->n && !rc; i++) {
        rc |= gf_i_buf_append(&b, s->keys[i], strlen(s->keys[i]));
        rc |= gf_i_buf_append(&b, " = ", 3);
        rc |= gf_i_buf_append(&b, s->values[i], strlen(s->values[i]));
        rc |= gf_i_buf_append(&b, "\n", 1);
    }
    for (size_t i = 0; i < s->nhist && !rc; i++) {
        rc |= gf_i_buf_append(&b, "history: ", 9);
        rc |= gf_i_buf_append(&b, s->history[i], strlen(s->history[i]));
        rc |= gf_i_buf_append(&b, "\n", 1);
    }
    size_t n = b.len;
    rc |= gf_i_buf_append(&b, "", 1);
    if (rc) {
        gf_i_buf_free(&b);
        return NULL;
    }
    if (len) *len = n;
    return (char *)b.data;
}

static void trim(char **start, char **end)
{
    while (*start < *end && isspace((unsigned char)**start)) (*start)++;
    while (*end > *start && isspace((unsigned char)(*end)[-1])) (*end)--;
}

int gf_scene_from_text(gf_scene *s, const char *text, size_t len, int *line)
{
    const char *p = text, *stop = text + len;
    int lineno = 0;
    while (p < stop) {
        lineno++;
        const char *nl = memchr(p, '\n', (size_t)(stop - p));
        const char *e = nl ? nl : stop;
        size_t ll = (size_t)(e - p);
        char *l = malloc(ll + 1);
        if (!l) return GF_ENOMEM;
        memcpy(l, p, ll);
        l[ll] = 0;
        p = nl ? nl + 1 : stop;
        if (memchr(l, 0, ll)) {
            free(l);
            if (line) *line = lineno;
            return GF_EFORMAT;
        }
        char *a = l, *z = l + ll;
        trim(&a, &z);
        *z = 0;
        int rc = GF_OK;
        if (*a == 0 || *a == '#') {
            /* blank or comment */
        } else if (!strncmp(a, "history:", 8)) {
            char *h = a + 8;
            while (isspace((unsigned char)*h)) h++;
            char *hd = strdup(h);
            rc = hd ? add_history_line(s, hd) : GF_ENOMEM;
            if (rc) free(hd);
        } else {
            char *eq = strchr(a, '=');
            if (!eq) {
                rc = GF_EFORMAT;
            } else {
                char *ka = a, *kz = eq, *va = eq + 1, *vz = z;
                trim(&ka, &kz);
                trim(&va, &vz);
                *kz = 0;
                *vz = 0;
                rc = gf_scene_set(s, ka, va);
                if (rc == GF_EINVAL) rc = GF_EFORMAT;
            }
        }
        free(l);
        if (rc) {
            if (line) *line = lineno;
            return rc;
        }
    }
    return GF_OK;
}

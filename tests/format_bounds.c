#define _XOPEN_SOURCE 700
/* format_bounds.c -- the library's side of the bounds and rules gframe(5)
 * states (issue 26), through its public API: the writer never writes what
 * readers refuse (non-finite values, a value beyond the float range, a
 * duplicate frame, a scene text beyond 2^24 bytes, a quantum beyond
 * 2^960); scenes of many keys keep their order, replace in place and
 * compare right (they are hashed now: a bug there would lose keys, not
 * time); and the check mode of gframe verify (gf_reader_check) inflates and
 * checks every block, decodes nothing and says a stream is sound when it
 * is.  Streams that break the rules are tests/hostile/mkhostile.py's, run
 * through the tools by tests/hostile_streams.sh. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "gframe.h"
#include "tap.h"

#define NP 5

static char *tmpname(const char *tag)
{
    static char buf[4][256];
    static int k;
    char *b = buf[k++ % 4];
    snprintf(b, 256, "%s/gf-bounds-%d-%s", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", (int)getpid(), tag);
    return b;
}

static gf_scene *small_scene(void)
{
    gf_scene *s = gf_scene_new();
    gf_scene_set(s, "L", "4");
    return s;
}

/* A writer over path with every field in `enc`, or NULL. */
static gf_writer *open_writer(const char *path, int enc, FILE **fp)
{
    gf_write_opts o;
    gf_write_opts_default(&o);
    for (int k = 0; k < GF_NFIELDS; k++) o.encoding[k] = enc;
    gf_scene *s = small_scene();
    *fp = fopen(path, "wb");
    gf_writer *w = NULL;
    if (gf_writer_open(&w, fileno(*fp), path, s, &o)) w = NULL;
    gf_scene_free(s);
    return w;
}

/* Frames the stream at path holds (-1 unless it reads to its end). */
static int count_frames(const char *path)
{
    gf_reader *r;
    const char *paths[] = {path};
    int rc = gf_reader_open(&r, paths, 1), n = 0;
    gf_frame f;
    while (!rc && (rc = gf_reader_next_frame(r, &f)) == GF_OK) n++;
    gf_reader_close(r);
    return rc == GF_END ? n : -1;
}

static void test_writer_refuses(void)
{
    double v[3 * NP];
    static const char *const name[GF_NENCODINGS] = {"f64", "f32", "quant"};
    for (int enc = 0; enc < GF_NENCODINGS; enc++) {
        for (int i = 0; i < 3 * NP; i++) v[i] = 0.25 * i;
        const char *path = tmpname("refuse");
        FILE *fp;
        gf_writer *w = open_writer(path, enc, &fp);
        gf_frame f = {.time = 0, .step = 0, .n = NP, .fields = GF_FIELD_BIT(GF_POS), .data = {v}};
        int good = w && gf_writer_put_frame(w, &f) == GF_OK;
        int dup = w ? gf_writer_put_frame(w, &f) : 0; /* t = 0, step 0 again */
        f.step = 1;
        int same_time = w ? gf_writer_put_frame(w, &f) : 0;
        f.time = 1, f.step = 2;
        v[4] = NAN;
        int nan = w ? gf_writer_put_frame(w, &f) : 0;
        v[4] = -INFINITY;
        int inf = w ? gf_writer_put_frame(w, &f) : 0;
        v[4] = 1e39; /* beyond the float range: f32 would store inf */
        int big = w ? gf_writer_put_frame(w, &f) : 0;
        ok(good && nan == GF_ERANGE && inf == GF_ERANGE, "%s: the writer refuses NaN and infinity (gframe(5): values are finite)",
           name[enc]);
        ok(big == (enc == GF_ENC_F64 ? GF_OK : GF_ERANGE), "%s: 1e39 is %s", name[enc],
           enc == GF_ENC_F64 ? "written" : "refused (beyond the float range, or the quantum's)");
        ok(dup == GF_EINVAL, "%s: a frame repeating the time and step of the one before it is refused", name[enc]);
        ok(same_time == GF_OK, "%s: the same time at another step is written", name[enc]);
        ok(w && gf_writer_close(w) == GF_OK && count_frames(path) == (enc == GF_ENC_F64 ? 3 : 2),
           "%s: a refused frame leaves the stream as it was: it reads to its end", name[enc]);
        fclose(fp);
        unlink(path);
    }
}

static void test_writer_limits(void)
{
    const char *path = tmpname("limits");
    gf_scene *s = gf_scene_new();
    /* 2^24 + 1 bytes of text: one key whose value takes them */
    size_t vlen = GF_MAX_SCENE_TEXT;
    char *val = malloc(vlen + 1);
    memset(val, 'x', vlen);
    val[vlen] = 0;
    gf_scene_set(s, "k", val);
    FILE *fp = fopen(path, "wb");
    gf_writer *w = NULL;
    int rc = gf_writer_open(&w, fileno(fp), path, s, NULL);
    ok(rc == GF_ELIMIT && !w, "a scene text beyond 2^24 bytes is refused (GF_ELIMIT), as readers refuse it");
    val[vlen - 8] = 0; /* "k = " and the newline: 2^24 - 3 bytes */
    gf_scene_set(s, "k", val);
    rewind(fp);
    rc = gf_writer_open(&w, fileno(fp), path, s, NULL);
    ok(rc == GF_OK && gf_writer_close(w) == GF_OK, "a scene text of just under 2^24 bytes is written");
    fflush(fp);
    ok(count_frames(path) == 0, "... and read back");
    fclose(fp);
    free(val);
    gf_scene_free(s);
    gf_write_opts o;
    gf_write_opts_default(&o);
    o.quantum[GF_POS] = 0x1p961;
    s = small_scene();
    fp = fopen(path, "wb");
    rc = gf_writer_open(&w, fileno(fp), path, s, &o);
    ok(rc == GF_EINVAL, "a quantum beyond 2^960 is refused (every Q q must be finite)");
    fclose(fp);
    gf_scene_free(s);
    unlink(path);
}

static void test_many_keys(void)
{
    enum { K = 200000 };
    gf_scene *s = gf_scene_new();
    char k[32], v[32];
    int rc = 0;
    for (int i = 0; i < K && !rc; i++) {
        snprintf(k, sizeof k, "key_%d", i);
        snprintf(v, sizeof v, "%d", i);
        rc = gf_scene_set(s, k, v);
    }
    for (int i = 0; i < K && !rc; i += 3) { /* replace every third, spelled with '-' */
        snprintf(k, sizeof k, "key-%d", i);
        snprintf(v, sizeof v, "r%d", i);
        rc = gf_scene_set(s, k, v);
    }
    int good = !rc && gf_scene_count(s) == K;
    for (int i = 0; i < K && good; i++) {
        snprintf(k, sizeof k, "key-%d", i);
        snprintf(v, sizeof v, i % 3 ? "%d" : "r%d", i);
        const char *got = gf_scene_get(s, k);
        good = got && !strcmp(got, v) && !strcmp(gf_scene_key(s, (size_t)i), k);
    }
    ok(good, "%d keys: each found, replaced in place, kept in the order first set", K);
    ok(!gf_scene_get(s, "key-200000") && !gf_scene_get(s, "key"), "keys never set are not found");
    gf_scene *d = gf_scene_dup(s);
    const char *diff = NULL;
    ok(d && gf_scene_same(s, d, &diff), "a copy of it is the same scene");
    gf_scene_set(d, "key-123456", "changed");
    int same = gf_scene_same(s, d, &diff);
    ok(!same && diff && !strcmp(diff, "key-123456"), "one value changed is named (%s)", diff ? diff : "none");
    size_t len;
    char *text = gf_scene_to_text(s, &len);
    gf_scene *p = gf_scene_new();
    int line = 0;
    ok(text && gf_scene_from_text(p, text, len, &line) == GF_OK && gf_scene_same(s, p, NULL) &&
           gf_scene_count(p) == K,
       "its text parses back to the same scene");
    free(text);
    gf_scene_free(p);
    gf_scene_free(d);
    gf_scene_free(s);
}

static void test_check_mode(void)
{
    const char *path = tmpname("check");
    FILE *fp;
    gf_writer *w = open_writer(path, GF_ENC_QUANT, &fp);
    double v[3 * NP];
    int rc = w ? GF_OK : GF_EINVAL;
    for (int t = 0; t < 30 && !rc; t++) {
        for (int i = 0; i < 3 * NP; i++) v[i] = 0.01 * i + 0.001 * t;
        gf_frame f = {.time = 0.1 * t, .step = (uint64_t)t, .n = NP, .fields = GF_ALL_FIELDS, .data = {v, v, v}};
        rc = gf_writer_put_frame(w, &f);
    }
    if (!rc) rc = gf_writer_close(w);
    fclose(fp);
    gf_reader *r;
    const char *paths[] = {path};
    if (!rc) rc = gf_reader_open(&r, paths, 1);
    int frames = 0, decoded = 0;
    if (!rc) {
        gf_reader_want(r, 0);
        gf_reader_check(r, GF_CHECK_BLOCKS | GF_CHECK_VALUES | GF_CHECK_INDEX);
        gf_frame f;
        while ((rc = gf_reader_next_frame(r, &f)) == GF_OK) frames++, decoded |= f.fields != 0;
        gf_reader_close(r);
    }
    ok(rc == GF_END && frames == 30 && !decoded,
       "check mode: a sound stream's 30 frames (delta-coded, an index) pass every check, no field decoded");
    rc = gf_reader_open(&r, paths, 1);
    if (!rc) {
        gf_reader_want(r, GF_FIELD_BIT(GF_VEL));
        gf_reader_check(r, GF_CHECK_BLOCKS);
        gf_frame f;
        frames = 0;
        int good = 1;
        while ((rc = gf_reader_next_frame(r, &f)) == GF_OK) {
            frames++;
            good &= f.fields == GF_FIELD_BIT(GF_VEL) && fabs(f.data[GF_VEL][7] - (0.07 + 0.001 * (frames - 1))) < 1e-7;
        }
        gf_reader_close(r);
        ok(rc == GF_END && frames == 30 && good, "check mode with one field decoded: its values, the others followed");
    }
    unlink(path);
}

int main(void)
{
    test_writer_refuses();
    test_writer_limits();
    test_many_keys();
    test_check_mode();
    return done();
}

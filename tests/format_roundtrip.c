#define _XOPEN_SOURCE 700
/* format_roundtrip.c -- what the frame format promises, checked through the
 * library's public API: every encoding and field set round-trips (bit-exact
 * for f64, to float rounding for f32, within quantum/2 for quant), scenes,
 * substrates and checkpoints come back, seeking works with and without an
 * index, and streams flow through a real pipe. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "gframe.h"
#include "tap.h"

#define NP 37
#define NF 230

static double traj[NF][GF_NFIELDS][3 * NP];

/* A random walk that wanders far (large unwrapped coordinates), Gaussian-ish
 * velocities, angular velocities, and one exactly-zero particle. */
static void make_traj(void)
{
    srand48(12345);
    for (int f = 0; f < NF; f++)
        for (int i = 0; i < NP; i++)
            for (int c = 0; c < 3; c++) {
                double prev = f ? traj[f - 1][GF_POS][3 * i + c] : (drand48() - 0.5) * 32;
                traj[f][GF_POS][3 * i + c] = i == 0 ? 0.0 : prev + (drand48() - 0.5) * (c == 2 ? 0.01 : 2.0);
                traj[f][GF_VEL][3 * i + c] = (drand48() + drand48() + drand48() - 1.5) * 30;
                traj[f][GF_OMEGA][3 * i + c] = (drand48() - 0.5) * 400;
            }
    traj[3][GF_VEL][5] = -0.0;
}

static gf_scene *make_scene(double L)
{
    gf_scene *s = gf_scene_new();
    gf_scene_set_double(s, "L", L);
    gf_scene_set(s, "n", "37");
    gf_scene_set(s, "en_scatterer", "0.36");
    char *argv[] = {"format_roundtrip", "--flag", "multi\nline"};
    gf_scene_add_history(s, "test", "0.0", 3, argv);
    return s;
}

static char *tmpname(const char *tag)
{
    static char buf[8][256];
    static int k;
    char *b = buf[k++ % 8];
    snprintf(b, 256, "%s/gf-test-%d-%s", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", (int)getpid(), tag);
    return b;
}

/* Write NF frames (time 0.01 f) to path; returns 0 on success. */
static int write_stream(const char *path, const gf_write_opts *o, unsigned fields, double t0, int nframes,
                        gf_scene *s, int with_substrate)
{
    FILE *fp = fopen(path, "wb");
    if (!fp) return -1;
    gf_writer *w;
    int rc = gf_writer_open(&w, fileno(fp), path, s, o);
    if (!rc && with_substrate) {
        double xy[6] = {0.1, 0.2, 3.5, 4.25, 15.9, 0.0};
        rc = gf_writer_put_substrate(w, 3, xy);
    }
    for (int f = 0; f < nframes && !rc; f++) {
        gf_frame fr = {.time = t0 + 0.01 * f, .step = (uint64_t)f * 1000, .n = NP, .fields = fields};
        for (int k = 0; k < GF_NFIELDS; k++) fr.data[k] = traj[f][k];
        rc = gf_writer_put_frame(w, &fr);
        if (!rc && f == 7) {
            uint32_t rng[4] = {1, 2, 3, 0xdeadbeef};
            gf_item items[2] = {{"rng", rng, sizeof rng}, {"acc", traj[f][GF_VEL], sizeof traj[f][GF_VEL]}};
            rc = gf_writer_put_checkpoint(w, fr.time, fr.step, items, 2);
        }
    }
    int rc2 = rc ? (gf_writer_abandon(w), rc) : gf_writer_close(w);
    fclose(fp);
    return rc2;
}

/* How far is decoded value y from what the encoding promises for x? 0 = as promised. */
static int within(int enc, double q, double x, double y)
{
    if (enc == GF_ENC_F64) return memcmp(&x, &y, sizeof x) == 0;
    if (enc == GF_ENC_F32) return y == (double)(float)x;
    return fabs(x - y) <= q / 2 * (1 + 1e-12) && y == (double)llround(x / q) * q;
}

static void test_encodings(void)
{
    unsigned sets[] = {GF_ALL_FIELDS, GF_FIELD_BIT(GF_POS), GF_FIELD_BIT(GF_POS) | GF_FIELD_BIT(GF_VEL)};
    for (int enc = 0; enc < GF_NENCODINGS; enc++)
        for (int si = 0; si < 3; si++) {
            gf_write_opts o;
            gf_write_opts_default(&o);
            for (int k = 0; k < GF_NFIELDS; k++) o.encoding[k] = enc;
            o.key_interval = 17;
            const char *path = tmpname("enc");
            gf_scene *s = make_scene(16);
            int rc = write_stream(path, &o, sets[si], 0, NF, s, 1);
            gf_scene_free(s);
            if (!ok(rc == 0, "write %s fields 0x%x: %s", gf_encoding_name(enc), sets[si], gf_strerror(rc))) continue;
            gf_reader *r;
            const char *paths[] = {path};
            rc = gf_reader_open(&r, paths, 1);
            ok(rc == 0, "open %s", gf_strerror(rc));
            int bad = 0, frames = 0;
            gf_frame f;
            while ((rc = gf_reader_next_frame(r, &f)) == GF_OK) {
                if (f.fields != sets[si] || f.n != NP || fabs(f.time - 0.01 * frames) > 0) bad++;
                for (int k = 0; k < GF_NFIELDS; k++)
                    if (f.fields & GF_FIELD_BIT(k))
                        for (int j = 0; j < 3 * NP; j++)
                            if (!within(enc, o.quantum[k], traj[frames][k][j], f.data[k][j])) bad++;
                frames++;
            }
            ok(rc == GF_END && frames == NF && bad == 0, "%s fields 0x%x: %d frames back, %d values off, end %s",
               gf_encoding_name(enc), sets[si], frames, bad, gf_strerror(rc));
            gf_reader_close(r);
            unlink(path);
        }
}

static void test_scene_substrate_checkpoint(void)
{
    gf_write_opts o;
    gf_write_opts_default(&o);
    const char *path = tmpname("scene");
    gf_scene *s = make_scene(16.5);
    write_stream(path, &o, GF_ALL_FIELDS, 0, 20, s, 1);
    gf_reader *r;
    const char *paths[] = {path};
    int rc = gf_reader_open(&r, paths, 1);
    const gf_scene *rs = gf_reader_scene(r);
    const char *key = NULL;
    ok(rc == 0 && gf_scene_same(s, rs, &key), "scene parameters round-trip");
    ok(rs && !strcmp(gf_scene_get(rs, "en-scatterer"), "0.36") && !strcmp(gf_scene_get(rs, "en_scatterer"), "0.36"),
       "keys: '_' and '-' are one spelling");
    double L = 0;
    ok(gf_scene_get_double(rs, "L", &L) == 0 && L == 16.5, "number parameter reads back exactly");
    ok(gf_scene_history_count(rs) == 1 && strstr(gf_scene_history(rs, 0), "test 0.0 ") &&
           strstr(gf_scene_history(rs, 0), "--flag multi line"),
       "history line kept, newlines flattened: %s", gf_scene_history(rs, 0));
    const double *xy;
    uint32_t ns = gf_reader_substrate(r, &xy);
    ok(ns == 3 && xy[2] == 3.5 && xy[3] == 4.25 && xy[4] == 15.9, "substrate round-trips exactly");
    uint32_t type;
    const void *pl;
    uint64_t len;
    int found = 0;
    while ((rc = gf_reader_next_raw(r, &type, &pl, &len)) == GF_OK)
        if (type == GF_REC_CHECKPOINT) {
            double t;
            uint64_t step;
            gf_item it[4];
            size_t ni;
            rc = gf_reader_checkpoint(r, pl, len, &t, &step, it, 4, &ni);
            const uint32_t *rng = it[0].data;
            found = rc == 0 && ni == 2 && !strcmp(it[0].name, "rng") && it[0].size == 16 && rng[3] == 0xdeadbeef &&
                    !strcmp(it[1].name, "acc") && !memcmp(it[1].data, traj[7][GF_VEL], sizeof traj[7][GF_VEL]) &&
                    step == 7000 && t == 0.07;
        }
    ok(found, "checkpoint items round-trip");
    ok(rc == GF_END, "raw reading ends at the end record");
    gf_reader_close(r);
    gf_scene_free(s);
    unlink(path);
}

static int read_positions_from(const char *path, double t, int expect_frame, int want_index_gone)
{
    (void)want_index_gone;
    gf_reader *r;
    const char *paths[] = {path};
    int rc = gf_reader_open(&r, paths, 1);
    if (rc) return 0;
    gf_reader_want(r, GF_FIELD_BIT(GF_POS));
    rc = gf_reader_seek_time(r, t);
    gf_frame f;
    int good = 1, k = expect_frame;
    if (rc) good = 0;
    while (good && (rc = gf_reader_next_frame(r, &f)) == GF_OK) {
        if (k >= NF || f.fields != GF_FIELD_BIT(GF_POS) || f.data[GF_VEL] != NULL) good = 0;
        else
            for (int j = 0; j < 3 * NP; j++)
                if (fabs(f.data[GF_POS][j] - traj[k][GF_POS][j]) > 0.5 * GF_QUANTUM_POS * (1 + 1e-9)) good = 0;
        k++;
    }
    gf_reader_close(r);
    return good && rc == GF_END && k == NF;
}

static void test_seek(void)
{
    for (int with_index = 0; with_index < 2; with_index++) {
        gf_write_opts o;
        gf_write_opts_default(&o);
        o.key_interval = 10;
        o.write_index = with_index;
        const char *path = tmpname("seek");
        gf_scene *s = make_scene(16);
        write_stream(path, &o, GF_ALL_FIELDS, 0, NF, s, 0);
        gf_scene_free(s);
        ok(read_positions_from(path, 1.234, 124, 0), "seek to t=1.234 %s index lands on frame 124 and decodes on",
           with_index ? "with" : "without");
        ok(read_positions_from(path, 0.0, 0, 0), "seek to the start %s index", with_index ? "with" : "without");
        ok(read_positions_from(path, 1.2, 120, 0), "seek onto a key frame %s index", with_index ? "with" : "without");
        unlink(path);
    }
}

static void test_pipe(void)
{
    int fds[2];
    if (pipe(fds)) return;
    pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        gf_write_opts o;
        gf_write_opts_default(&o);
        gf_scene *s = make_scene(16);
        gf_writer *w;
        int rc = gf_writer_open(&w, fds[1], "pipe", s, &o);
        for (int f = 0; f < NF && !rc; f++) {
            gf_frame fr = {.time = 0.01 * f, .step = (uint64_t)f, .n = NP, .fields = GF_ALL_FIELDS};
            for (int k = 0; k < GF_NFIELDS; k++) fr.data[k] = traj[f][k];
            rc = gf_writer_put_frame(w, &fr);
        }
        rc = rc ? rc : gf_writer_close(w);
        gf_scene_free(s);
        _exit(rc ? 1 : 0);
    }
    close(fds[1]);
    gf_reader *r;
    int rc = gf_reader_open_fd(&r, fds[0], "pipe");
    int frames = 0;
    gf_frame f;
    gf_reader_seek_time(r, 0.5); /* on a pipe: reads forward */
    while (!rc && (rc = gf_reader_next_frame(r, &f)) == GF_OK) frames++;
    int status;
    waitpid(pid, &status, 0);
    ok(rc == GF_END && frames == NF - 50 && WIFEXITED(status) && WEXITSTATUS(status) == 0,
       "through a real pipe, seeking forward to t=0.5: %d frames, %s", frames, gf_strerror(rc));
    gf_reader_close(r);
    close(fds[0]);
}

static void test_multifile(void)
{
    gf_write_opts o;
    gf_write_opts_default(&o);
    const char *a = tmpname("a"), *b = tmpname("b"), *c = tmpname("c"), *d = tmpname("d");
    gf_scene *s = make_scene(16), *s2 = make_scene(17);
    write_stream(a, &o, GF_ALL_FIELDS, 0, 100, s, 1);
    /* the continuation holds frames 100.. of the same trajectory */
    FILE *fp = fopen(b, "wb");
    gf_writer *w;
    gf_writer_open(&w, fileno(fp), b, s, &o);
    double xy[6] = {0.1, 0.2, 3.5, 4.25, 15.9, 0.0};
    gf_writer_put_substrate(w, 3, xy);
    for (int f = 100; f < NF; f++) {
        gf_frame fr = {.time = 0.01 * f, .step = (uint64_t)f * 1000, .n = NP, .fields = GF_ALL_FIELDS};
        for (int k = 0; k < GF_NFIELDS; k++) fr.data[k] = traj[f][k];
        gf_writer_put_frame(w, &fr);
    }
    gf_writer_close(w);
    fclose(fp);
    write_stream(c, &o, GF_ALL_FIELDS, 0.5, 10, s, 1);  /* goes back in time */
    write_stream(d, &o, GF_ALL_FIELDS, 5.0, 10, s2, 1); /* another scene */

    const char *ab[] = {a, b};
    gf_reader *r;
    int rc = gf_reader_open(&r, ab, 2), frames = 0, bad = 0;
    gf_frame f;
    while (!rc && (rc = gf_reader_next_frame(r, &f)) == GF_OK) {
        if (fabs(f.data[GF_POS][7] - traj[frames][GF_POS][7]) > 0.5 * GF_QUANTUM_POS * (1 + 1e-9)) bad++;
        frames++;
    }
    ok(rc == GF_END && frames == NF && !bad, "two files read as one trajectory (%d frames)", frames);
    gf_reader_close(r);

    gf_reader_open(&r, ab, 2);
    rc = gf_reader_seek_time(r, 1.5);
    rc = rc ? rc : gf_reader_next_frame(r, &f);
    ok(rc == 0 && fabs(f.time - 1.5) < 1e-12 && fabs(f.data[GF_POS][9] - traj[150][GF_POS][9]) <= 0.5 * GF_QUANTUM_POS * (1 + 1e-9),
       "seek into the second file");
    gf_reader_close(r);

    const char *ac[] = {a, c}, *ad[] = {a, d};
    const char *file;
    uint64_t rec, off;
    gf_reader_open(&r, ac, 2);
    while ((rc = gf_reader_next_frame(r, &f)) == GF_OK) {}
    gf_reader_where(r, &file, &rec, &off);
    ok(rc == GF_ESEQUENCE && !strcmp(file, c), "a file going back in time is refused and named (%s: %s)", file,
       gf_reader_detail(r));
    gf_reader_close(r);
    rc = gf_reader_open(&r, ad, 2);
    while (!rc && (rc = gf_reader_next_frame(r, &f)) == GF_OK) {}
    gf_reader_where(r, &file, &rec, &off);
    ok(rc == GF_ESEQUENCE && !strcmp(file, d) && strstr(gf_reader_detail(r), "'L'"),
       "a file of another scene is refused and named (%s)", gf_reader_detail(r));
    gf_reader_close(r);
    gf_scene_free(s);
    gf_scene_free(s2);
    unlink(a), unlink(b), unlink(c), unlink(d);
}

static void test_writer_refusals(void)
{
    gf_write_opts o;
    gf_write_opts_default(&o);
    gf_scene *s = make_scene(16);
    const char *path = tmpname("ref");
    FILE *fp = fopen(path, "wb");
    gf_writer *w;
    gf_writer_open(&w, fileno(fp), path, s, &o);
    double big[3 * NP];
    memcpy(big, traj[0][GF_POS], sizeof big);
    big[4] = 1e12; /* 1e19 quanta: beyond exact representation */
    gf_frame fr = {.time = 0, .n = NP, .fields = GF_FIELD_BIT(GF_POS), .data = {big}};
    ok(gf_writer_put_frame(w, &fr) == GF_ERANGE, "quant refuses a value it cannot hold within quantum/2");
    big[4] = NAN;
    ok(gf_writer_put_frame(w, &fr) == GF_ERANGE, "quant refuses NaN");
    fr.data[0] = traj[0][GF_POS];
    ok(gf_writer_put_frame(w, &fr) == GF_OK, "the writer goes on after a refused frame");
    fr.time = -1;
    ok(gf_writer_put_frame(w, &fr) == GF_EINVAL, "time going back is refused");
    fr.time = 1;
    fr.n = NP - 1;
    ok(gf_writer_put_frame(w, &fr) == GF_EINVAL, "a change of particle count is refused");
    ok(gf_writer_close(w) == GF_OK, "close after refusals");
    fclose(fp);
    gf_reader *r;
    const char *paths[] = {path};
    int rc = gf_reader_open(&r, paths, 1), frames = 0;
    gf_frame f;
    while (!rc && (rc = gf_reader_next_frame(r, &f)) == GF_OK) frames++;
    ok(rc == GF_END && frames == 1, "only the accepted frame was stored");
    gf_reader_close(r);
    gf_scene_free(s);
    unlink(path);
}

/* A stream cut by a crash after a flush, resumed from the position a
 * checkpoint would have kept, is byte for byte the uninterrupted stream. */
static void test_resume(void)
{
    gf_write_opts o;
    gf_write_opts_default(&o);
    o.key_interval = 7;
    gf_scene *s = make_scene(16);
    const char *a = tmpname("resa"), *b = tmpname("resb");
    write_stream(a, &o, GF_ALL_FIELDS, 0, NF, s, 1);
    int okall = 1;
    for (int cut = 0; cut < NF; cut += 23) {
        FILE *fp = fopen(b, "w+b");
        gf_writer *w;
        gf_writer_open(&w, fileno(fp), b, s, &o);
        double xy[6] = {0.1, 0.2, 3.5, 4.25, 15.9, 0.0};
        gf_writer_put_substrate(w, 3, xy);
        uint64_t bytes = 0;
        uint32_t crc = 0;
        for (int f = 0; f < NF; f++) {
            if (f == cut) {
                gf_writer_flush(w);
                gf_writer_position(w, &bytes, &crc);
            }
            if (f == cut + 5) break; /* the crash: frames after the flush are lost or half-written */
            gf_frame fr = {.time = 0.01 * f, .step = (uint64_t)f * 1000, .n = NP, .fields = GF_ALL_FIELDS};
            for (int k = 0; k < GF_NFIELDS; k++) fr.data[k] = traj[f][k];
            gf_writer_put_frame(w, &fr);
            if (f == 7) {
                uint32_t rng[4] = {1, 2, 3, 0xdeadbeef};
                gf_item items[2] = {{"rng", rng, sizeof rng}, {"acc", traj[f][GF_VEL], sizeof traj[f][GF_VEL]}};
                gf_writer_put_checkpoint(w, fr.time, fr.step, items, 2);
            }
        }
        gf_writer_flush(w);
        gf_writer_abandon(w);
        if (write(fileno(fp), "garbage", 7) != 7) okall = 0;
        fflush(fp);
        int rc = gf_writer_resume(&w, fileno(fp), b, &o, bytes, crc ^ 1);
        if (rc != GF_ECRC) okall = 0;
        rc = gf_writer_resume(&w, fileno(fp), b, &o, bytes, crc);
        for (int f = cut; f < NF && !rc; f++) {
            gf_frame fr = {.time = 0.01 * f, .step = (uint64_t)f * 1000, .n = NP, .fields = GF_ALL_FIELDS};
            for (int k = 0; k < GF_NFIELDS; k++) fr.data[k] = traj[f][k];
            rc = gf_writer_put_frame(w, &fr);
            if (!rc && f == 7) {
                uint32_t rng[4] = {1, 2, 3, 0xdeadbeef};
                gf_item items[2] = {{"rng", rng, sizeof rng}, {"acc", traj[f][GF_VEL], sizeof traj[f][GF_VEL]}};
                rc = gf_writer_put_checkpoint(w, fr.time, fr.step, items, 2);
            }
        }
        if (!rc) rc = gf_writer_close(w);
        fclose(fp);
        /* compare bytes after the scene (its history line carries a time) */
        FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
        int same = rc == 0 && fa && fb;
        int ca, cb;
        while (same && (ca = fgetc(fa)) != EOF) {
            cb = fgetc(fb);
            if (ca != cb) same = 0;
        }
        if (same && fgetc(fb) != EOF) same = 0;
        if (fa) fclose(fa);
        if (fb) fclose(fb);
        if (!same) {
            diag("resume after frame %d: %s", cut, gf_strerror(rc));
            okall = 0;
        }
    }
    ok(okall, "a stream resumed at a flushed position is byte-identical to the uninterrupted one; a wrong CRC is refused");
    gf_scene_free(s);
    unlink(a), unlink(b);
}

int main(void)
{
    make_traj();
    test_encodings();
    test_scene_substrate_checkpoint();
    test_seek();
    test_pipe();
    test_multifile();
    test_writer_refusals();
    test_resume();
    return done();
}

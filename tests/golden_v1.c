/* golden_v1.c -- a small stream of format 1.0, kept in tests/data, must stay
 * readable with the same values by every later version of the library.
 *
 * The stream was written once by `golden_v1.t --write tests/data/v1.0.gfr`
 * with the values of expected() below: positions quant (key frames every 3),
 * velocities f32, angular velocities f64, a substrate and a checkpoint.  The
 * test reads it and compares with expected() within what each encoding
 * promises. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gframe.h"
#include "tap.h"

#define NP 4
#define NF 7

static double expected(int frame, int field, int j)
{
    return (field + 1) * 3.7 * sin(0.37 * frame + 1.3 * j + field) + (field == 0 ? 10 + frame * 0.21 : 0);
}

static int write_golden(const char *path)
{
    FILE *fp = fopen(path, "wb");
    if (!fp) return 1;
    gf_scene *s = gf_scene_new();
    gf_scene_set(s, "L", "16");
    gf_scene_set(s, "sigma", "0.44");
    char *argv[] = {"golden_v1.t", "--write"};
    gf_scene_add_history(s, "golden", "1.0", 2, argv);
    gf_write_opts o;
    gf_write_opts_default(&o);
    o.encoding[GF_VEL] = GF_ENC_F32;
    o.encoding[GF_OMEGA] = GF_ENC_F64;
    o.quantum[GF_POS] = 1e-6;
    o.key_interval = 3;
    gf_writer *w;
    if (gf_writer_open(&w, fileno(fp), path, s, &o)) return 1;
    double xy[6] = {0.5, 1.5, 2.5, 3.5, 4.5, 5.5};
    gf_writer_put_substrate(w, 3, xy);
    double v[GF_NFIELDS][3 * NP];
    for (int f = 0; f < NF; f++) {
        for (int k = 0; k < GF_NFIELDS; k++)
            for (int j = 0; j < 3 * NP; j++) v[k][j] = expected(f, k, j);
        gf_frame fr = {.time = 0.25 * f, .step = (uint64_t)f * 100, .n = NP, .fields = GF_ALL_FIELDS,
                       .data = {v[0], v[1], v[2]}};
        gf_writer_put_frame(w, &fr);
        if (f == 2) {
            gf_item it = {"note", "golden", 6};
            gf_writer_put_checkpoint(w, fr.time, fr.step, &it, 1);
        }
    }
    int rc = gf_writer_close(w);
    fclose(fp);
    gf_scene_free(s);
    return rc != 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && !strcmp(argv[1], "--write")) return write_golden(argv[2]);
    const char *path = getenv("GOLDEN") ? getenv("GOLDEN") : "tests/data/v1.0.gfr";
    gf_reader *r;
    const char *paths[] = {path};
    int rc = gf_reader_open(&r, paths, 1);
    if (!ok(rc == GF_OK, "open %s: %s", path, gf_strerror(rc))) return done();
    unsigned major, minor;
    gf_reader_version(r, &major, &minor);
    ok(major == 1 && minor == 0, "format version 1.0");
    const gf_scene *s = gf_reader_scene(r);
    ok(!strcmp(gf_scene_get(s, "L"), "16") && !strcmp(gf_scene_get(s, "sigma"), "0.44"), "scene parameters");
    ok(gf_scene_history_count(s) == 1 && strstr(gf_scene_history(s, 0), "golden 1.0"), "history");
    const double *xy;
    ok(gf_reader_substrate(r, &xy) == 3 && xy[5] == 5.5, "substrate");
    gf_frame f;
    int frames = 0, bad = 0;
    while ((rc = gf_reader_next_frame(r, &f)) == GF_OK) {
        if (f.time != 0.25 * frames || f.step != (uint64_t)frames * 100 || f.n != NP) bad++;
        for (int j = 0; j < 3 * NP; j++) {
            if (fabs(f.data[GF_POS][j] - expected(frames, GF_POS, j)) > 0.5e-6 * (1 + 1e-9)) bad++;
            if (f.data[GF_VEL][j] != (double)(float)expected(frames, GF_VEL, j)) bad++;
            if (f.data[GF_OMEGA][j] != expected(frames, GF_OMEGA, j)) bad++;
        }
        frames++;
    }
    ok(rc == GF_END && frames == NF && bad == 0, "%d frames with the expected values (%d off)", frames, bad);
    gf_reader_stats st;
    gf_reader_get_stats(r, &st);
    ok(st.checkpoints == 1 && st.has_index, "checkpoint and index present");
    gf_reader_close(r);
    return done();
}

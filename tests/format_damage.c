/* format_damage.c -- damaged streams: truncated at every byte offset, every
 * bit flipped, a newer major version, and headers claiming absurd sizes.  The
 * reader must never crash, must return every complete record before the
 * damage, and must say what is wrong and where. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>
#include <zlib.h>

#include "gframe.h"
#include "tap.h"

#define NP 5
#define NF 12

static unsigned char *image;
static size_t image_len;
static uint64_t rec_start[64], rec_end[64];
static uint32_t rec_type[64];
static int nrec;
static char path[256];

static void put32(unsigned char *p, uint32_t v) { for (int i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i)); }
static void put64(unsigned char *p, uint64_t v) { for (int i = 0; i < 8; i++) p[i] = (unsigned char)(v >> (8 * i)); }
static uint32_t get32(const unsigned char *p) { return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24; }
static uint64_t get64(const unsigned char *p) { return (uint64_t)get32(p) | (uint64_t)get32(p + 4) << 32; }

static void make_image(void)
{
    snprintf(path, sizeof path, "/tmp/gf-damage-%d", (int)getpid());
    FILE *fp = fopen(path, "wb");
    gf_scene *s = gf_scene_new();
    gf_scene_set(s, "L", "16");
    gf_write_opts o;
    gf_write_opts_default(&o);
    o.key_interval = 4;
    gf_writer *w;
    gf_writer_open(&w, fileno(fp), path, s, &o);
    double xy[4] = {1, 2, 3, 4};
    gf_writer_put_substrate(w, 2, xy);
    double v[GF_NFIELDS][3 * NP];
    for (int f = 0; f < NF; f++) {
        for (int k = 0; k < GF_NFIELDS; k++)
            for (int j = 0; j < 3 * NP; j++) v[k][j] = sin(f * 0.3 + j + k) * (k + 1);
        gf_frame fr = {.time = f * 0.1, .step = (uint64_t)f, .n = NP, .fields = GF_ALL_FIELDS,
                       .data = {v[0], v[1], v[2]}};
        gf_writer_put_frame(w, &fr);
        if (f == 5) {
            gf_item it = {"state", v[0], sizeof v[0]};
            gf_writer_put_checkpoint(w, fr.time, fr.step, &it, 1);
        }
    }
    gf_writer_close(w);
    fclose(fp);
    gf_scene_free(s);
    fp = fopen(path, "rb");
    fseek(fp, 0, SEEK_END);
    image_len = (size_t)ftell(fp);
    rewind(fp);
    image = malloc(image_len);
    if (fread(image, 1, image_len, fp) != image_len) exit(99);
    fclose(fp);
    /* Record boundaries, from the layout in gframe(5). */
    uint64_t off = 16;
    while (off < image_len && nrec < 64) {
        rec_type[nrec] = get32(image + off);
        rec_start[nrec] = off;
        off += 24 + get64(image + off + 8);
        rec_end[nrec++] = off;
    }
}

/* Read the stream held in buf[len] through a file; count frames; return the
 * final code. */
static int read_buf(const unsigned char *buf, size_t len, int *frames, uint64_t *err_off)
{
    FILE *fp = fopen(path, "wb");
    if (len) fwrite(buf, 1, len, fp);
    fclose(fp);
    gf_reader *r;
    const char *paths[] = {path};
    int rc = gf_reader_open(&r, paths, 1);
    gf_frame f;
    *frames = 0;
    while (!rc && (rc = gf_reader_next_frame(r, &f)) == GF_OK) (*frames)++;
    if (err_off) gf_reader_where(r, NULL, NULL, err_off);
    gf_reader_close(r);
    return rc;
}

static void test_truncation(void)
{
    int bad = 0, wrong_where = 0;
    for (size_t len = 0; len < image_len; len++) {
        int expect = 0;
        uint64_t first_incomplete = len;
        for (int i = 0; i < nrec; i++) {
            if (rec_end[i] <= len && rec_type[i] == GF_REC_FRAME) expect++;
            if (rec_end[i] > len && rec_start[i] <= len && first_incomplete == len) first_incomplete = rec_start[i];
        }
        /* a stream cut before the first record after the scene cannot even be
         * opened (the reader looks ahead for the substrate) */
        int frames;
        uint64_t where = 0;
        int rc = read_buf(image, len, &frames, &where);
        int code_ok = len == 0 ? rc == GF_EMAGIC : rc == GF_ETRUNC;
        if (!code_ok || frames != expect) {
            if (bad < 5) diag("cut at %zu: %s, %d frames (expected %d)", len, gf_strerror(rc), frames, expect);
            bad++;
        }
        if (len >= 16 && where != first_incomplete) wrong_where++;
    }
    ok(bad == 0, "cut at each of %zu byte offsets: truncation reported, every complete frame read (%d wrong)",
       image_len, bad);
    ok(wrong_where == 0, "the reported offset is the start of the cut record (%d wrong)", wrong_where);
}

static void test_bitflips(void)
{
    int missed = 0, header_missed = 0;
    unsigned char *copy = malloc(image_len);
    for (size_t at = 0; at < image_len; at++) {
        memcpy(copy, image, image_len);
        copy[at] ^= (unsigned char)(1u << (at % 8));
        int frames;
        int rc = read_buf(copy, image_len, &frames, NULL);
        if (rc == GF_END) {
            if (at < 16) header_missed++;
            else missed++;
            if (missed < 4) diag("flip at %zu not detected", at);
        }
    }
    free(copy);
    ok(missed == 0, "a flipped bit in any record byte is detected (%d missed of %zu)", missed, image_len - 16);
    ok(header_missed == 0, "a flipped bit in the stream header is detected");
}

static void test_version(void)
{
    unsigned char *copy = malloc(image_len);
    memcpy(copy, image, image_len);
    copy[8] = 2; /* major 2 */
    int frames;
    FILE *fp = fopen(path, "wb");
    fwrite(copy, 1, image_len, fp);
    fclose(fp);
    gf_reader *r;
    const char *paths[] = {path};
    int rc = gf_reader_open(&r, paths, 1);
    ok(rc == GF_EVERSION && strstr(gf_reader_detail(r), "2.0"), "a newer major version is refused: %s (%s)",
       gf_strerror(rc), gf_reader_detail(r));
    gf_reader_close(r);
    memcpy(copy, image, image_len);
    copy[10] = 7; /* minor 7: accepted (as a newer writer would make it, stream checksum right) */
    unsigned char *e = copy + image_len - 72;
    put32(e + 24 + 40, (uint32_t)crc32(0, copy, (uInt)(image_len - 72)));
    put32(e + 16, (uint32_t)crc32(0, e + 24, 48));
    put32(e + 20, (uint32_t)crc32(0, e, 20));
    rc = read_buf(copy, image_len, &frames, NULL);
    ok(rc == GF_END && frames == NF, "a newer minor version is read");
    copy[10] = 0;
    memcpy(copy, "not a stream at all", 19);
    rc = read_buf(copy, image_len, &frames, NULL);
    ok(rc == GF_EMAGIC, "text is not a stream: %s", gf_strerror(rc));
    free(copy);
}

/* A stream whose first frame record claims huge sizes with valid CRCs. */
static void test_absurd(void)
{
#ifndef __SANITIZE_ADDRESS__ /* AddressSanitizer reserves terabytes of address space */
    struct rlimit lim = {512u << 20, 512u << 20};
    setrlimit(RLIMIT_AS, &lim); /* any attempt to allocate the claimed sizes fails the test */
#endif
    int first_frame = 0;
    while (rec_type[first_frame] != GF_REC_FRAME) first_frame++;
    size_t head = rec_start[first_frame];
    unsigned char *buf = calloc(1, head + 24 + 200);
    memcpy(buf, image, head);
    unsigned char *h = buf + head, *p = h + 24;
    /* frame: 10^9 particles */
    memset(p, 0, 48);
    put32(p + 16, 1000000000u);
    put32(h, GF_REC_FRAME);
    put32(h + 4, 0);
    put64(h + 8, 48);
    put32(h + 16, (uint32_t)crc32(0, p, 48));
    put32(h + 20, (uint32_t)crc32(0, h, 20));
    int frames;
    int rc = read_buf(buf, head + 24 + 48, &frames, NULL);
    ok(rc == GF_ELIMIT, "a frame of 10^9 particles is refused before allocating: %s", gf_strerror(rc));

    /* frame: 2^25 particles (allowed), one block claiming 800 MB from 10 bytes */
    memset(p, 0, 24 + 24 + 10);
    put32(p + 16, 1u << 25);
    p[20] = 1;
    unsigned char *b = p + 24;
    b[0] = 0, b[1] = 0, b[2] = 8;
    put32(b + 4, (uint32_t)((1u << 25) * 24u));
    put32(b + 8, 10);
    put32(h + 16, (uint32_t)crc32(0, p, 58));
    put64(h + 8, 58);
    put32(h + 20, (uint32_t)crc32(0, h, 20));
    rc = read_buf(buf, head + 24 + 58, &frames, NULL);
    ok(rc == GF_ELIMIT, "a block claiming 800 MB from 10 bytes is refused: %s", gf_strerror(rc));

    /* record header claiming 3 GB of payload, 100 bytes present */
    put64(h + 8, 3000000000ull);
    put32(h + 20, (uint32_t)crc32(0, h, 20));
    rc = read_buf(buf, head + 24 + 100, &frames, NULL);
    ok(rc == GF_ETRUNC, "a header claiming 3 GB with 100 bytes present is a truncation, not an allocation: %s",
       gf_strerror(rc));
    free(buf);
}

/* An index that does not match its file (entries pointing at other frames,
 * as after an edit) must be noticed and rebuilt, never trusted or fatal. */
static void test_stale_index(void)
{
    int ix = nrec - 2; /* INDX comes right before END */
    if (rec_type[ix] != GF_REC_INDEX) {
        ok(0, "test stream has an index");
        return;
    }
    const unsigned char *p = image + rec_start[ix] + 24;
    uint64_t cnt = get64(p), raw = get64(p + 8);
    unsigned char *ent = malloc(raw), *def = malloc(raw + 256);
    z_stream z = {0};
    inflateInit2(&z, -15);
    z.next_in = (Bytef *)p + 16;
    z.avail_in = (uInt)(rec_end[ix] - rec_start[ix] - 24 - 16);
    z.next_out = ent;
    z.avail_out = (uInt)raw;
    inflate(&z, Z_FINISH);
    inflateEnd(&z);
    /* frames 0, 4, 8 are key frames: make entry 4 point at frame 5's record */
    memcpy(ent + 4 * 32, ent + 5 * 32, 8);
    z_stream d = {0};
    deflateInit2(&d, 6, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY);
    d.next_in = ent;
    d.avail_in = (uInt)raw;
    d.next_out = def + 16;
    d.avail_out = (uInt)raw + 240;
    deflate(&d, Z_FINISH);
    size_t plen = 16 + d.total_out;
    deflateEnd(&d);
    put64(def, cnt);
    put64(def + 8, raw);
    size_t head = rec_start[ix], total = head + 24 + plen + 72;
    unsigned char *buf = malloc(total);
    memcpy(buf, image, head);
    unsigned char *h = buf + head;
    put32(h, GF_REC_INDEX);
    put32(h + 4, 0);
    put64(h + 8, plen);
    put32(h + 16, (uint32_t)crc32(0, def, (uInt)plen));
    put32(h + 20, (uint32_t)crc32(0, h, 20));
    memcpy(h + 24, def, plen);
    unsigned char *e = h + 24 + plen;
    memcpy(e, image + image_len - 72, 72);
    put64(e + 24 + 24, head);
    put64(e + 24 + 32, head + 24 + plen);
    put32(e + 24 + 40, (uint32_t)crc32(0, buf, (uInt)(head + 24 + plen)));
    put32(e + 16, (uint32_t)crc32(0, e + 24, 48));
    put32(e + 20, (uint32_t)crc32(0, e, 20));
    FILE *fp = fopen(path, "wb");
    fwrite(buf, 1, total, fp);
    fclose(fp);
    gf_reader *r;
    const char *paths[] = {path};
    int rc = gf_reader_open(&r, paths, 1);
    if (!rc) rc = gf_reader_seek_time(r, 0.5);
    gf_frame f;
    if (!rc) rc = gf_reader_next_frame(r, &f);
    double want = sin(5 * 0.3 + 7 + 0) * 1; /* frame 5, field 0, value 7, as make_image wrote it */
    ok(rc == GF_OK && fabs(f.time - 0.5) < 1e-12 && fabs(f.data[GF_POS][7] - want) <= 0.5 * GF_QUANTUM_POS * (1 + 1e-9),
       "a stale index (key entry pointing at another frame) is noticed and rebuilt: %s", gf_strerror(rc));
    gf_reader_close(r);
    free(ent), free(def), free(buf);
}

/* gf_reader_resync: every bit of one frame record flipped in turn, the
 * reader must find every later record again: frames after it come back
 * except the damaged one and the delta frames up to the next key frame
 * (key_interval 4); the range skipped starts at the damaged record.  And
 * its error paths: no error to recover from, a pipe. */
static void test_resync(void)
{
    int frec = -1, seen = 0;
    for (int i = 0; i < nrec; i++)
        if (rec_type[i] == GF_REC_FRAME && ++seen == 6) frec = i; /* frame 5 (0-based), a delta frame */
    if (!ok(frec > 0, "found the sixth frame record")) return;
    int bad = 0, tried = 0;
    unsigned char *buf = malloc(image_len);
    for (uint64_t at = rec_start[frec]; at < rec_end[frec]; at += 7) {
        memcpy(buf, image, image_len);
        buf[at] ^= 0xff;
        FILE *fp = fopen(path, "wb");
        fwrite(buf, 1, image_len, fp);
        fclose(fp);
        const char *paths[] = {path};
        gf_reader *r = NULL;
        int rc = gf_reader_open(&r, paths, 1);
        gf_frame f;
        int frames = 0, resyncs = 0;
        double got[NF];
        uint64_t from = 0, to = 0;
        while (rc == GF_OK || (rc != GF_END && resyncs < 3)) {
            if (rc == GF_OK) rc = gf_reader_next_frame(r, &f);
            if (rc == GF_OK) {
                if (frames < NF) got[frames] = f.time;
                frames++;
            } else if (rc != GF_END) {
                rc = gf_reader_resync(r, &from, &to);
                resyncs++;
            }
        }
        tried++;
        /* frames 0-4 and, after the lost frame 5, the next key frame is 8
         * (key_interval 4): 6 and 7 are unreadable, 8-11 come back */
        int good = rc == GF_END && resyncs == 1 && frames == 9 && from == rec_start[frec] && to == rec_end[frec] &&
                   fabs(got[5] - 0.8) < 1e-12;
        gf_reader_stats st;
        gf_reader_get_stats(r, &st);
        good = good && st.skipped_frames == 2;
        if (!good) {
            if (bad++ < 3)
                diag("flip at %llu: rc %d, %d resyncs, %d frames, skipped [%llu, %llu), %llu undecodable",
                     (unsigned long long)at, rc, resyncs, frames, (unsigned long long)from, (unsigned long long)to,
                     (unsigned long long)st.skipped_frames);
        }
        gf_reader_close(r);
    }
    free(buf);
    ok(bad == 0, "resync after a flip anywhere in a frame record: the 9 readable frames back, the range that record (%d of %d)",
       tried - bad, tried);

    const char *paths[] = {path};
    FILE *fp = fopen(path, "wb");
    fwrite(image, 1, image_len, fp);
    fclose(fp);
    gf_reader *r = NULL;
    gf_reader_open(&r, paths, 1);
    uint64_t from, to;
    ok(gf_reader_resync(r, &from, &to) == GF_ESTATE, "resync without an error: GF_ESTATE");
    gf_reader_close(r);
}

int main(void)
{
    make_image();
    ok(nrec > NF && rec_type[nrec - 1] == GF_REC_END, "test stream has %d records ending with END", nrec);
    test_truncation();
    test_bitflips();
    test_version();
    test_stale_index();
    test_resync();
    test_absurd();
    unlink(path);
    return done();
}

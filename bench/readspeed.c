/* readspeed.c -- how fast libgframe reads a stream, against plain zlib inflate
 * of the very same compressed bytes, in one run.
 *
 *   readspeed FILE [REPEATS]
 *
 * Prints best-of-REPEATS times for: reading every frame with all fields
 * decoded (inflate, unshuffle, decode, CRCs, file reads); reading positions
 * only; and inflating every block of the file, already in memory, with one
 * reused z_stream (the floor: no format work at all).  The block walk uses
 * the layout of gframe(5) directly, which is why this file includes the
 * library's internal header.
 */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <zlib.h>

#include "gf_internal.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double time_library(const char *path, unsigned want, uint64_t *frames, uint64_t *values)
{
    double t0 = now();
    gf_reader *r;
    const char *paths[] = {path};
    int rc = gf_reader_open(&r, paths, 1);
    gf_reader_want(r, want);
    gf_frame f;
    *frames = *values = 0;
    while (!rc && (rc = gf_reader_next_frame(r, &f)) == GF_OK) {
        (*frames)++;
        for (int k = 0; k < GF_NFIELDS; k++)
            if (f.fields & GF_FIELD_BIT(k)) *values += 3 * (uint64_t)f.n;
    }
    if (rc != GF_END) {
        fprintf(stderr, "readspeed: %s: %s\n", path, gf_strerror(rc));
        exit(1);
    }
    gf_reader_close(r);
    return now() - t0;
}

typedef struct {
    const unsigned char *data;
    uint32_t comp, raw;
} block;

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: readspeed FILE [REPEATS]\n");
        return 2;
    }
    int repeats = argc > 2 ? atoi(argv[2]) : 5;
    FILE *fp = fopen(argv[1], "rb");
    if (!fp) {
        perror(argv[1]);
        return 1;
    }
    fseek(fp, 0, SEEK_END);
    size_t len = (size_t)ftell(fp);
    rewind(fp);
    unsigned char *img = malloc(len);
    if (!img || fread(img, 1, len, fp) != len) return 1;
    fclose(fp);

    size_t nb = 0, cap = 1024;
    block *b = malloc(cap * sizeof *b);
    size_t maxraw = 0;
    uint64_t comp_total = 0, raw_total = 0;
    for (size_t off = GF_HEADER_LEN; off + GF_RECHDR_LEN <= len;) {
        uint32_t type = gf_i_get32(img + off);
        uint64_t plen = gf_i_get64(img + off + 8);
        const unsigned char *p = img + off + GF_RECHDR_LEN;
        if (type == GF_REC_FRAME) {
            unsigned nblocks = gf_i_get16(p + 20);
            size_t at = GF_FRAME_PREFIX_LEN;
            for (unsigned k = 0; k < nblocks; k++) {
                if (nb == cap) b = realloc(b, (cap *= 2) * sizeof *b);
                b[nb].raw = gf_i_get32(p + at + 4);
                b[nb].comp = gf_i_get32(p + at + 8);
                b[nb].data = p + at + GF_BLOCKHDR_LEN;
                if (b[nb].raw > maxraw) maxraw = b[nb].raw;
                comp_total += b[nb].comp;
                raw_total += b[nb].raw;
                at += GF_BLOCKHDR_LEN + b[nb].comp;
                nb++;
            }
        }
        off += GF_RECHDR_LEN + plen;
    }
    unsigned char *out = malloc(maxraw + 1);
    z_stream z = {0};
    inflateInit2(&z, -15);
    double best_inflate = 1e30, best_all = 1e30, best_pos = 1e30;
    uint64_t frames = 0, values = 0, pos_values = 0;
    for (int rep = 0; rep < repeats; rep++) {
        double t0 = now();
        for (size_t i = 0; i < nb; i++) {
            inflateReset(&z);
            z.next_in = (Bytef *)b[i].data;
            z.avail_in = b[i].comp;
            z.next_out = out;
            z.avail_out = b[i].raw;
            if (inflate(&z, Z_FINISH) != Z_STREAM_END) return 1;
        }
        double ti = now() - t0;
        if (ti < best_inflate) best_inflate = ti;
        double ta = time_library(argv[1], GF_ALL_FIELDS, &frames, &values);
        if (ta < best_all) best_all = ta;
        double tp = time_library(argv[1], GF_FIELD_BIT(GF_POS), &frames, &pos_values);
        if (tp < best_pos) best_pos = tp;
    }
    inflateEnd(&z);
    printf("file: %s, %zu bytes, %llu frames, %zu blocks, %.1f MB inflated\n", argv[1], len,
           (unsigned long long)frames, nb, (double)raw_total / 1e6);
    printf("plain inflate of the blocks (in memory): %8.4f s  %7.1f MB/s of inflated data\n", best_inflate,
           (double)raw_total / best_inflate / 1e6);
    printf("libgframe, all fields decoded:           %8.4f s  %7.1f M values/s  ratio %.2f to plain inflate\n",
           best_all, (double)values / best_all / 1e6, best_all / best_inflate);
    printf("libgframe, positions only:               %8.4f s  %7.1f M values/s\n", best_pos,
           (double)pos_values / best_pos / 1e6);
    (void)comp_total;
    free(out);
    free(b);
    free(img);
    return 0;
}

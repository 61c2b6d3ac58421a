/* fuzz_reader.c -- libFuzzer target for the stream reader: any bytes, read
 * as a gframe stream (every record type, every encoding; the seed corpus
 * holds real streams), must give a clean result or a clean error, never a
 * crash, a hang or a sanitizer report.
 *
 *   make fuzz            builds build-fuzz/fuzz_reader with clang
 *   build-fuzz/fuzz_reader -max_total_time=1800 CORPUS_DIR
 */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <stdint.h>
#include <stdio.h>
#include <sys/mman.h>
#include <unistd.h>

#include "gframe.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    int fd = memfd_create("fuzz", 0);
    if (fd < 0) return 0;
    if (size && write(fd, data, size) != (ssize_t)size) {
        close(fd);
        return 0;
    }
    lseek(fd, 0, SEEK_SET);
    for (int pass = 0; pass < 2; pass++) {
        gf_reader *r = NULL;
        lseek(fd, 0, SEEK_SET);
        int rc = gf_reader_open_fd(&r, fd, "fuzz");
        if (!rc) {
            gf_reader_want(r, pass ? GF_FIELD_BIT(GF_POS) : GF_ALL_FIELDS);
            /* the second pass also seeks (index, then rebuild on damage) */
            if (pass) rc = gf_reader_seek_time(r, 0.05);
            gf_frame f;
            int frames = 0;
            while (!rc && (rc = gf_reader_next_frame(r, &f)) == GF_OK && frames < 100000) frames++;
        }
        gf_reader_close(r);
    }
    /* raw records and checkpoints */
    gf_reader *r = NULL;
    lseek(fd, 0, SEEK_SET);
    if (!gf_reader_open_fd(&r, fd, "fuzz")) {
        uint32_t type;
        const void *pl;
        uint64_t len;
        while (gf_reader_next_raw(r, &type, &pl, &len) == GF_OK)
            if (type == GF_REC_CHECKPOINT) {
                double t;
                uint64_t step;
                gf_item items[8];
                size_t n;
                gf_reader_checkpoint(r, pl, len, &t, &step, items, 8, &n);
            }
    }
    gf_reader_close(r);
    close(fd);
    return 0;
}

/* fuzz_reader.c -- libFuzzer target for the stream reader: any bytes, read
 * as a gframe stream (every record type, every encoding; the seed corpus
 * holds real streams), must give a clean result or a clean error, never a
 * crash, a hang or a sanitizer report -- and hold memory in proportion to
 * the input (gframe(5), MEMORY): under a sanitizer that offers allocation
 * hooks (ASan: make fuzz, make check SANITIZE=address) every allocation is
 * counted, and a step whose peak exceeds its bound aborts, which the fuzzer
 * reports as a crash.  The bounds follow from the format, S the input's
 * bytes and n the scatterers:
 *  - opening (scene and substrate): 48 n for the substrate, and the scene
 *    parsed, some 20 bytes per byte of text, whose length is at most 1040 S
 *    and 2^24 (a scene text held by its claimed length breaks this);
 *  - checking without decoding (gframe verify's path): one inflated block,
 *    at most 1040 S in a buffer of up to twice that, and 64 bytes per frame
 *    (a check that decodes values breaks this);
 *  - decoding: a block and, per field, 24 bytes per grain of values and 24
 *    of delta chain, 8 and 8 per inflated byte of width 1, the block in a
 *    buffer of up to twice its length: about 19,000 S
 *    (an allocation by a count the data do not back breaks this).
 * Each bound has 16 MiB more for buffers of fixed size.
 *
 *   make fuzz            builds build-fuzz/fuzz_reader with clang
 *   build-fuzz/fuzz_reader -max_total_time=1800 CORPUS_DIR
 */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

#include "gframe.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Allocation hooks of the sanitizers (weak: absent without one). */
extern int __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void *, size_t),
                                                     void (*)(const volatile void *)) __attribute__((weak));
extern size_t __sanitizer_get_allocated_size(const volatile void *) __attribute__((weak));

static size_t live, peak, base; /* bytes allocated now, the most since the pass began, and then */
static int counting;

static void on_malloc(const volatile void *p, size_t n)
{
    (void)p;
    live += n;
    if (live > peak) peak = live;
}

static void on_free(const volatile void *p)
{
    if (p) live -= __sanitizer_get_allocated_size(p);
}

/* Start counting a pass (once: install the hooks). */
static void pass_begin(void)
{
    if (!counting && __sanitizer_install_malloc_and_free_hooks && __sanitizer_get_allocated_size) {
        __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
        counting = 1;
    }
    base = peak = live;
}

/* The step held at most bound bytes (plus 16 MiB for buffers of fixed
 * size), or abort saying what it held. */
static void pass_end(const char *what, size_t size, double bound)
{
    if (!counting) return;
    double held = (double)(peak - base);
    bound += 16.0 * 1024 * 1024;
    if (held > bound) {
        fprintf(stderr, "fuzz_reader: %s held %.0f bytes for %zu input bytes, beyond its bound of %.0f\n", what, held,
                size, bound);
        abort();
    }
}

#define DECODE_PER_BYTE 19000.0
#define CHECK_PER_BYTE 2300.0

/* Open a reader over fd, counting what opening holds. */
static int open_counted(gf_reader **r, int fd, size_t size)
{
    pass_begin();
    int rc = gf_reader_open_fd(r, fd, "fuzz");
    double text = 1040.0 * (double)size;
    if (text > (double)GF_MAX_SCENE_TEXT) text = GF_MAX_SCENE_TEXT;
    pass_end("opening", size, 48.0 * (*r ? gf_reader_substrate(*r, NULL) : 0) + 20 * text + 4.0 * (double)size);
    pass_begin();
    return rc;
}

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
        int rc = open_counted(&r, fd, size);
        if (!rc) {
            gf_reader_want(r, pass ? GF_FIELD_BIT(GF_POS) : GF_ALL_FIELDS);
            /* the second pass also seeks (index, then rebuild on damage) */
            if (pass) rc = gf_reader_seek_time(r, 0.05);
            gf_frame f;
            int frames = 0;
            while (!rc && (rc = gf_reader_next_frame(r, &f)) == GF_OK && frames < 100000) frames++;
        }
        gf_reader_close(r);
        pass_end(pass ? "reading positions after a seek" : "decoding every field", size, DECODE_PER_BYTE * (double)size);
    }
    /* gframe verify's path: every block checked, nothing decoded */
    {
        gf_reader *r = NULL;
        lseek(fd, 0, SEEK_SET);
        if (!open_counted(&r, fd, size)) {
            gf_reader_want(r, 0);
            gf_reader_check(r, GF_CHECK_BLOCKS | GF_CHECK_VALUES | GF_CHECK_INDEX);
            gf_frame f;
            int frames = 0;
            while (gf_reader_next_frame(r, &f) == GF_OK && frames < 100000) frames++;
        }
        gf_reader_close(r);
        pass_end("checking every block", size, CHECK_PER_BYTE * (double)size);
    }
    /* raw records and checkpoints */
    gf_reader *r = NULL;
    lseek(fd, 0, SEEK_SET);
    if (!open_counted(&r, fd, size)) {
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
    pass_end("reading raw records and checkpoints", size, DECODE_PER_BYTE * (double)size);
    close(fd);
    return 0;
}

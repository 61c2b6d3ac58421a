/* gf_internal.h -- shared by the library's files, not installed.
 *
 * Byte-order helpers (the format is little-endian whatever the machine), the
 * growable buffer, and the field codec used by both reader and writer.  Names
 * start with gf_i_ so they stay inside the library's prefix.
 */
#ifndef GF_INTERNAL_H
#define GF_INTERNAL_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <zlib.h>

#include "gframe.h"

#define GF_MAGIC "\x89GFR\r\n\x1a\n" /* PNG-style: catches text-mode mangling */
#define GF_MAGIC_LEN 8
#define GF_HEADER_LEN 16        /* magic, u16 major, u16 minor, u32 flags */
#define GF_RECHDR_LEN 24        /* u32 type, u32 flags, u64 len, u32 crc, u32 hdr crc */
#define GF_FRAME_PREFIX_LEN 24  /* f64 time, u64 step, u32 n, u16 nblocks, u16 flags */
#define GF_BLOCKHDR_LEN 24      /* u8 field, enc, width, flags; u32 raw, comp, 0; f64 q */
#define GF_END_PAYLOAD_LEN 48
#define GF_END_RECORD_LEN (GF_RECHDR_LEN + GF_END_PAYLOAD_LEN)
#define GF_INDEX_ENTRY_LEN 32   /* u64 offset, f64 time, u64 step, u32 flags, u32 0 */
#define GF_FRAME_KEY 1u         /* frame flag: no block is delta-coded */
#define GF_BLOCK_DELTA 1u       /* block flag: values are differences */
/* Deflate never expands data more than about 1032:1 when inflated; any claim
 * beyond this ratio is corrupt and refused before allocating. */
#define GF_MAX_INFLATE_RATIO 1040u

static inline void gf_i_put16(unsigned char *p, uint16_t v) { p[0] = (unsigned char)v; p[1] = (unsigned char)(v >> 8); }
static inline void gf_i_put32(unsigned char *p, uint32_t v) { for (int i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i)); }
static inline void gf_i_put64(unsigned char *p, uint64_t v) { for (int i = 0; i < 8; i++) p[i] = (unsigned char)(v >> (8 * i)); }
static inline uint16_t gf_i_get16(const unsigned char *p) { return (uint16_t)(p[0] | (p[1] << 8)); }
static inline uint32_t gf_i_get32(const unsigned char *p) { uint32_t v = 0; for (int i = 3; i >= 0; i--) v = (v << 8) | p[i]; return v; }
static inline uint64_t gf_i_get64(const unsigned char *p) { uint64_t v = 0; for (int i = 7; i >= 0; i--) v = (v << 8) | p[i]; return v; }
static inline void gf_i_putf64(unsigned char *p, double d) { uint64_t v; memcpy(&v, &d, 8); gf_i_put64(p, v); }
static inline double gf_i_getf64(const unsigned char *p) { uint64_t v = gf_i_get64(p); double d; memcpy(&d, &v, 8); return d; }

/* A growable byte buffer. */
typedef struct {
    unsigned char *data;
    size_t len, cap;
} gf_i_buf;
int gf_i_buf_reserve(gf_i_buf *b, size_t cap);   /* GF_OK or GF_ENOMEM */
int gf_i_buf_append(gf_i_buf *b, const void *p, size_t n);
void gf_i_buf_free(gf_i_buf *b);

/* A deflate or inflate state kept across blocks: initialising zlib costs
 * more than compressing a small block, so each handle keeps one and resets it. */
typedef struct {
    z_stream z;
    int ready; /* 1 deflate, 2 inflate */
    int level;
} gf_i_zs;
/* Raw deflate of src into dst (appended), at level. */
int gf_i_deflate(gf_i_zs *zs, gf_i_buf *dst, const void *src, size_t len, int level);
/* Raw inflate of exactly raw_len bytes from src[comp_len] into out; GF_EZLIB
 * or GF_EFORMAT when the data do not inflate to exactly raw_len bytes. */
int gf_i_inflate(gf_i_zs *zs, void *out, size_t raw_len, const void *src, size_t comp_len);
/* The same into b (its contents replaced; b->len = raw_len after), growing b
 * with the output really produced, never by the claimed raw_len alone: data
 * that claim more than they inflate to cost only what they do inflate to.
 * GF_ENOMEM when b cannot grow. */
int gf_i_inflate_buf(gf_i_zs *zs, gf_i_buf *b, size_t raw_len, const void *src, size_t comp_len);
void gf_i_zs_end(gf_i_zs *zs);

/* Field codec.  Values are 3 n doubles (xyz per particle).
 * Encode: writes the block body (before deflate) into body, sets *width and
 * *delta_used.  prev (may be NULL) holds the previous frame's quantised
 * integers for delta coding; cur receives this frame's (for QUANT).
 * GF_ERANGE for a value the encoding cannot hold: one that is not finite
 * (gframe(5): values are finite numbers), beyond the float range for F32,
 * or of |v / quantum| >= 2^52 for QUANT. */
int gf_i_encode(int encoding, double quantum, const double *v, uint32_t n,
                const int64_t *prev, int64_t *cur, gf_i_buf *body, unsigned *width);
/* Decode a block body back into 3 n doubles v (xyz per particle).  For
 * QUANT, chain (3 n values, component-major) holds the previous frame's
 * integers when delta is set and receives this frame's: the delta chain,
 * updated in place; NULL for F64 and F32, which need no other memory. */
int gf_i_decode(int encoding, double quantum, unsigned width, int delta,
                const unsigned char *body, size_t body_len, uint32_t n, int64_t *chain, double *v);
/* 1 when every value of a block body is finite; 0 otherwise, with *bad the
 * component-major index (component * n + grain) of the first that is not.
 * Quant values always are (gf_i_quantum_ok). */
int gf_i_finite(int encoding, const unsigned char *body, uint32_t n, size_t *bad);
/* A quantum the format allows: positive and at most 2^960, so that Q q is
 * finite for every stored integer Q (|Q| <= 2^63). */
#define GF_MAX_QUANTUM 0x1p960
static inline int gf_i_quantum_ok(double q) { return q > 0 && q <= GF_MAX_QUANTUM; }
/* Body length a block of n particles must have. */
size_t gf_i_body_len(int encoding, unsigned width, uint32_t n);

/* Byte (un)shuffle of m values of w bytes: plane k holds byte k of each. */
void gf_i_shuffle(unsigned char *dst, const unsigned char *src, size_t m, unsigned w);
void gf_i_unshuffle(unsigned char *dst, const unsigned char *src, size_t m, unsigned w);

/* CRC32 (zlib's) of a buffer. */
uint32_t gf_i_crc(uint32_t crc, const void *p, size_t n);

/* Record header encode/decode. */
void gf_i_rechdr_put(unsigned char *h, uint32_t type, uint64_t len, uint32_t crc);
/* GF_OK, GF_ECRC for a damaged header, GF_ELIMIT for an absurd length. */
int gf_i_rechdr_get(const unsigned char *h, uint32_t *type, uint64_t *len, uint32_t *crc);

/* Known record type? */
int gf_i_known_type(uint32_t type);

#endif

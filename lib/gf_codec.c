/* gf_codec.c -- how field values become bytes and back.
 *
 * Three encodings (gframe(5)):
 *  f64    the IEEE bits of each double, lossless;
 *  f32    the IEEE bits of each value rounded to float;
 *  quant  q = round(v / quantum) as an integer, optionally the difference from
 *         the previous frame's q (positions change little between frames),
 *         zigzag-mapped to unsigned and stored in the fewest bytes that hold
 *         the block's largest value.
 * In every encoding values are ordered by component (all x, then all y, then
 * all z: each has its own range) and byte-shuffled (plane k holds byte k of
 * every value, as HDF5's shuffle filter does) so that deflate sees the slowly
 * varying high bytes together.  That, not cleverness in deflate, is where the
 * compression comes from.
 */
#include <math.h>

#include "gf_internal.h"

int gf_i_buf_reserve(gf_i_buf *b, size_t cap)
{
    if (cap <= b->cap) return GF_OK;
    size_t c = b->cap ? b->cap : 4096;
    while (c < cap) {
        if (c > SIZE_MAX / 2) return GF_ENOMEM;
        c *= 2;
    }
    unsigned char *p = realloc(b->data, c);
    if (!p) return GF_ENOMEM;
    b->data = p;
    b->cap = c;
    return GF_OK;
}

int gf_i_buf_append(gf_i_buf *b, const void *p, size_t n)
{
    if (n > SIZE_MAX - b->len) return GF_ENOMEM;
    int rc = gf_i_buf_reserve(b, b->len + n);
    if (rc) return rc;
    if (n) memcpy(b->data + b->len, p, n);
    b->len += n;
    return GF_OK;
}

void gf_i_buf_free(gf_i_buf *b)
{
    free(b->data);
    b->data = NULL;
    b->len = b->cap = 0;
}

uint32_t gf_i_crc(uint32_t crc, const void *p, size_t n)
{
    const unsigned char *c = p;
    /* zlib's crc32 takes a uInt length: feed large buffers in pieces */
    while (n > 0) {
        uInt k = n > (1u << 30) ? (1u << 30) : (uInt)n;
        crc = (uint32_t)crc32(crc, c, k);
        c += k;
        n -= k;
    }
    return crc;
}

void gf_i_zs_end(gf_i_zs *zs)
{
    if (zs->ready == 1) deflateEnd(&zs->z);
    if (zs->ready == 2) inflateEnd(&zs->z);
    zs->ready = 0;
}

int gf_i_deflate(gf_i_zs *zs, gf_i_buf *dst, const void *src, size_t len, int level)
{
    if (len > UINT32_MAX) return GF_ELIMIT;
    if (zs->ready == 1 && zs->level == level) {
        if (deflateReset(&zs->z) != Z_OK) return GF_EZLIB;
    } else {
        gf_i_zs_end(zs);
        memset(&zs->z, 0, sizeof zs->z);
        if (deflateInit2(&zs->z, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) return GF_EZLIB;
        zs->ready = 1;
        zs->level = level;
    }
    uLong bound = deflateBound(&zs->z, (uLong)len);
    int rc = gf_i_buf_reserve(dst, dst->len + bound);
    if (rc) return rc;
    zs->z.next_in = (Bytef *)src;
    zs->z.avail_in = (uInt)len;
    zs->z.next_out = dst->data + dst->len;
    zs->z.avail_out = (uInt)bound;
    int zr = deflate(&zs->z, Z_FINISH);
    if (zr != Z_STREAM_END) return GF_EZLIB;
    dst->len += bound - zs->z.avail_out;
    return GF_OK;
}

static int inflate_start(gf_i_zs *zs)
{
    if (zs->ready == 2) return inflateReset(&zs->z) == Z_OK ? GF_OK : GF_EZLIB;
    gf_i_zs_end(zs);
    memset(&zs->z, 0, sizeof zs->z);
    if (inflateInit2(&zs->z, -15) != Z_OK) return GF_EZLIB;
    zs->ready = 2;
    return GF_OK;
}

int gf_i_inflate(gf_i_zs *zs, void *out, size_t raw_len, const void *src, size_t comp_len)
{
    if (raw_len > UINT32_MAX || comp_len > UINT32_MAX) return GF_ELIMIT;
    int rc = inflate_start(zs);
    if (rc) return rc;
    zs->z.next_in = (Bytef *)src;
    zs->z.avail_in = (uInt)comp_len;
    zs->z.next_out = out;
    zs->z.avail_out = (uInt)raw_len;
    int zr = inflate(&zs->z, Z_FINISH);
    size_t got = raw_len - zs->z.avail_out;
    if (zr != Z_STREAM_END || got != raw_len || zs->z.avail_in != 0) return GF_EFORMAT;
    return GF_OK;
}

int gf_i_inflate_buf(gf_i_zs *zs, gf_i_buf *b, size_t raw_len, const void *src, size_t comp_len)
{
    b->len = 0;
    if (raw_len > UINT32_MAX || comp_len > UINT32_MAX) return GF_ELIMIT;
    if (!b->cap && gf_i_buf_reserve(b, 1)) return GF_ENOMEM; /* zlib wants somewhere to write, even nothing */
    if (b->cap >= raw_len) { /* the usual case after the first frame: one call */
        int rc = gf_i_inflate(zs, b->data, raw_len, src, comp_len);
        if (!rc) b->len = raw_len;
        return rc;
    }
    int rc = inflate_start(zs);
    if (rc) return rc;
    zs->z.next_in = (Bytef *)src;
    zs->z.avail_in = (uInt)comp_len;
    for (;;) {
        if (b->len == b->cap) {
            /* grow with what the data really give: doubling, never past raw_len */
            size_t want = b->cap < (1u << 20) ? (1u << 20) : 2 * b->cap;
            if (want > raw_len) want = raw_len;
            if (gf_i_buf_reserve(b, want)) return GF_ENOMEM;
        }
        size_t room = (b->cap < raw_len ? b->cap : raw_len) - b->len;
        if (room == 0) break; /* raw_len bytes out: the stream must end here */
        zs->z.next_out = b->data + b->len;
        zs->z.avail_out = (uInt)room;
        int zr = inflate(&zs->z, Z_NO_FLUSH);
        b->len += room - zs->z.avail_out;
        if (zr == Z_STREAM_END) return b->len == raw_len && zs->z.avail_in == 0 ? GF_OK : GF_EFORMAT;
        if (zr != Z_OK) return GF_EFORMAT; /* corrupt, or the input ran out (Z_BUF_ERROR) */
    }
    /* exactly raw_len bytes so far: only the end of the stream may follow */
    unsigned char extra;
    zs->z.next_out = &extra;
    zs->z.avail_out = 1;
    int zr = inflate(&zs->z, Z_FINISH);
    return zr == Z_STREAM_END && zs->z.avail_out == 1 && zs->z.avail_in == 0 ? GF_OK : GF_EFORMAT;
}

void gf_i_shuffle(unsigned char *dst, const unsigned char *src, size_t m, unsigned w)
{
    for (unsigned k = 0; k < w; k++) {
        unsigned char *plane = dst + (size_t)k * m;
        for (size_t i = 0; i < m; i++) plane[i] = src[i * w + k];
    }
}

void gf_i_unshuffle(unsigned char *dst, const unsigned char *src, size_t m, unsigned w)
{
    for (unsigned k = 0; k < w; k++) {
        const unsigned char *plane = src + (size_t)k * m;
        for (size_t i = 0; i < m; i++) dst[i * w + k] = plane[i];
    }
}

size_t gf_i_body_len(int encoding, unsigned width, uint32_t n)
{
    size_t m = (size_t)n * 3;
    switch (encoding) {
    case GF_ENC_F64: return m * 8;
    case GF_ENC_F32: return m * 4;
    case GF_ENC_QUANT: return m * width;
    }
    return 0;
}

/* Component-major index of particle i, component c. */
#define CM(i, c, n) ((size_t)(c) * (n) + (i))

static uint64_t zigzag(int64_t d) { return ((uint64_t)d << 1) ^ (uint64_t)(d >> 63); }
static int64_t unzigzag(uint64_t u) { return (int64_t)(u >> 1) ^ -(int64_t)(u & 1); }

/* Largest |v / quantum| we accept: beyond 2^52 the integer can no longer be
 * represented exactly as a double and rounding would no longer be bounded by
 * quantum / 2. */
#define GF_QUANT_LIMIT 4503599627370496.0 /* 2^52 */

int gf_i_encode(int encoding, double quantum, const double *v, uint32_t n,
                const int64_t *prev, int64_t *cur, gf_i_buf *body, unsigned *width)
{
    size_t m = (size_t)n * 3;
    unsigned w = 8;
    if (encoding == GF_ENC_F32) w = 4;
    if (encoding == GF_ENC_QUANT) {
        if (!gf_i_quantum_ok(quantum)) return GF_EINVAL;
        uint64_t maxz = 0;
        for (uint32_t i = 0; i < n; i++)
            for (int c = 0; c < 3; c++) {
                double s = v[3 * (size_t)i + c] / quantum;
                if (!(fabs(s) < GF_QUANT_LIMIT)) return GF_ERANGE; /* also NaN */
                int64_t q = llround(s);
                cur[CM(i, c, n)] = q;
                uint64_t z = zigzag(prev ? q - prev[CM(i, c, n)] : q);
                if (z > maxz) maxz = z;
            }
        w = 1;
        while (w < 8 && (maxz >> (8 * w)) != 0) w++;
    } else if (encoding != GF_ENC_F64 && encoding != GF_ENC_F32) {
        return GF_EINVAL;
    }
    /* Stage the little-endian values contiguously, then shuffle into body. */
    size_t need = m * w;
    unsigned char *stage = malloc(need ? need : 1);
    if (!stage) return GF_ENOMEM;
    for (uint32_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) {
            size_t j = CM(i, c, n);
            unsigned char *p = stage + j * w;
            double x = v[3 * (size_t)i + c];
            if (encoding == GF_ENC_F64) {
                uint64_t u;
                if (!isfinite(x)) goto not_finite;
                memcpy(&u, &x, 8);
                gf_i_put64(p, u);
            } else if (encoding == GF_ENC_F32) {
                float f = (float)x;
                uint32_t u;
                if (!isfinite(f)) goto not_finite; /* also a double beyond the float range */
                memcpy(&u, &f, 4);
                gf_i_put32(p, u);
            } else {
                int64_t q = cur[j];
                uint64_t z = zigzag(prev ? q - prev[j] : q);
                for (unsigned k = 0; k < w; k++) p[k] = (unsigned char)(z >> (8 * k));
            }
        }
    body->len = 0;
    int rc = gf_i_buf_reserve(body, need);
    if (!rc) {
        gf_i_shuffle(body->data, stage, m, w);
        body->len = need;
    }
    free(stage);
    *width = w;
    return rc;
not_finite: /* gframe(5): values are finite numbers */
    free(stage);
    return GF_ERANGE;
}

/* Values are gathered from the byte planes a piece at a time: each plane's
 * part of a piece is a short sequential sweep (vectorisable), the piece's
 * accumulator stays in the first-level cache, and no scratch array as long
 * as the block is needed. */
#define DECODE_PIECE 1024

int gf_i_decode(int encoding, double quantum, unsigned width, int delta,
                const unsigned char *body, size_t body_len, uint32_t n, int64_t *chain, double *v)
{
    size_t m = (size_t)n * 3;
    unsigned w = encoding == GF_ENC_F64 ? 8 : encoding == GF_ENC_F32 ? 4 : width;
    if (encoding < 0 || encoding >= GF_NENCODINGS || w < 1 || w > 8) return GF_EFORMAT;
    if (encoding == GF_ENC_QUANT && !gf_i_quantum_ok(quantum)) return GF_EFORMAT;
    if (encoding != GF_ENC_QUANT && delta) return GF_EFORMAT;
    if (body_len != m * w) return GF_EFORMAT;
    if (encoding == GF_ENC_QUANT && !chain) return GF_ESTATE;
    uint64_t acc[DECODE_PIECE];
    for (int c = 0; c < 3; c++) {
        for (uint32_t i0 = 0; i0 < n; i0 += DECODE_PIECE) {
            uint32_t len = n - i0 < DECODE_PIECE ? n - i0 : DECODE_PIECE;
            size_t at = (size_t)c * n + i0; /* component-major index of the piece's first value */
            for (uint32_t j = 0; j < len; j++) acc[j] = body[at + j];
            for (unsigned k = 1; k < w; k++) {
                const unsigned char *plane = body + (size_t)k * m + at;
                unsigned shift = 8 * k;
                for (uint32_t j = 0; j < len; j++) acc[j] |= (uint64_t)plane[j] << shift;
            }
            double *out = v + 3 * (size_t)i0 + c;
            if (encoding == GF_ENC_F64) {
                for (uint32_t j = 0; j < len; j++) memcpy(&out[3 * (size_t)j], &acc[j], 8);
            } else if (encoding == GF_ENC_F32) {
                for (uint32_t j = 0; j < len; j++) {
                    uint32_t u = (uint32_t)acc[j];
                    float f;
                    memcpy(&f, &u, 4);
                    out[3 * (size_t)j] = f;
                }
            } else {
                int64_t *q = chain + at;
                for (uint32_t j = 0; j < len; j++) {
                    int64_t d = unzigzag(acc[j]);
                    q[j] = delta ? (int64_t)((uint64_t)d + (uint64_t)q[j]) : d; /* wraps, never UB */
                    out[3 * (size_t)j] = (double)q[j] * quantum;
                }
            }
        }
    }
    return GF_OK;
}

int gf_i_finite(int encoding, const unsigned char *body, uint32_t n, size_t *bad)
{
    size_t m = (size_t)n * 3;
    /* an IEEE value is not finite when its exponent bits are all ones: in
     * binary64 bits 52..62 (bytes 6 and 7), in binary32 bits 23..30 (bytes
     * 2 and 3); the shuffled planes hold those bytes of every value */
    const unsigned char *lo, *hi;
    unsigned char lomask;
    if (encoding == GF_ENC_F64) lo = body + 6 * m, hi = body + 7 * m, lomask = 0xf0;
    else if (encoding == GF_ENC_F32) lo = body + 2 * m, hi = body + 3 * m, lomask = 0x80;
    else return 1; /* quant: |Q| < 2^63 and q <= 2^960, so Q q is finite */
    for (size_t j = 0; j < m; j++)
        if ((hi[j] & 0x7f) == 0x7f && (lo[j] & lomask) == lomask) {
            *bad = j;
            return 0;
        }
    return 1;
}

void gf_i_rechdr_put(unsigned char *h, uint32_t type, uint64_t len, uint32_t crc)
{
    gf_i_put32(h, type);
    gf_i_put32(h + 4, 0);
    gf_i_put64(h + 8, len);
    gf_i_put32(h + 16, crc);
    gf_i_put32(h + 20, gf_i_crc(0, h, 20));
}

int gf_i_rechdr_get(const unsigned char *h, uint32_t *type, uint64_t *len, uint32_t *crc)
{
    if (gf_i_get32(h + 20) != gf_i_crc(0, h, 20)) return GF_ECRC;
    *type = gf_i_get32(h);
    *len = gf_i_get64(h + 8);
    *crc = gf_i_get32(h + 16);
    if (*len > GF_MAX_RECORD) return GF_ELIMIT;
    return GF_OK;
}

int gf_i_known_type(uint32_t type)
{
    switch (type) {
    case GF_REC_SCENE: case GF_REC_SUBSTRATE: case GF_REC_FRAME:
    case GF_REC_CHECKPOINT: case GF_REC_INDEX: case GF_REC_END:
        return 1;
    }
    return 0;
}

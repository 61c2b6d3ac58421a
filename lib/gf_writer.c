/* gf_writer.c -- writing a frame stream.
 *
 * The writer only appends: it never seeks, so it writes to pipes as well as to
 * files.  Records are built whole in memory (a frame is at most a few MB) and
 * then written with their header.  A running CRC of every byte written lets a
 * checkpoint remember exactly what output it corresponds to.  Write errors are
 * sticky: after the first one every call returns it, and nothing more is
 * written, so a half-failed stream is never extended with garbage.
 */
#include <errno.h>
#include <math.h>
#include <sys/stat.h>
#include <unistd.h>

#include "gf_internal.h"

struct gf_writer {
    int fd;
    const char *name;
    gf_write_opts opts;
    gf_i_buf out;         /* bytes not yet written to fd */
    gf_i_buf payload;     /* record under construction */
    gf_i_buf body;        /* one block before deflate */
    gf_i_buf index;       /* GF_INDEX_ENTRY_LEN bytes per frame */
    uint64_t bytes;       /* bytes handed to out so far (= stream offset) */
    uint32_t crc;         /* CRC32 of those bytes */
    uint64_t records, frames, checkpoints;
    uint32_t n;           /* particle count, from the first frame */
    int have_n;
    double last_time;
    uint64_t last_step;
    int64_t *q[2][GF_NFIELDS]; /* quantised values of the previous frame / this one */
    int has_prev[GF_NFIELDS];
    double prev_quantum[GF_NFIELDS];
    unsigned since_key;
    int force_key;
    int substrate_done;
    int err;
    gf_i_zs zs;
};

void gf_write_opts_default(gf_write_opts *o)
{
    memset(o, 0, sizeof *o);
    for (int f = 0; f < GF_NFIELDS; f++) o->encoding[f] = GF_ENC_QUANT;
    o->quantum[GF_POS] = GF_QUANTUM_POS;
    o->quantum[GF_VEL] = GF_QUANTUM_VEL;
    o->quantum[GF_OMEGA] = GF_QUANTUM_OMEGA;
    o->key_interval = 100;
    o->level = 6;
    o->write_index = 1;
}

static int flush_out(gf_writer *w)
{
    size_t done = 0;
    while (done < w->out.len) {
        ssize_t k = write(w->fd, w->out.data + done, w->out.len - done);
        if (k < 0) {
            if (errno == EINTR) continue;
            return errno == EPIPE ? GF_EPIPE : GF_ESYS;
        }
        done += (size_t)k;
    }
    w->out.len = 0;
    return GF_OK;
}

static int emit(gf_writer *w, const void *p, size_t n)
{
    w->crc = gf_i_crc(w->crc, p, n);
    w->bytes += n;
    int rc = gf_i_buf_append(&w->out, p, n);
    if (!rc && w->out.len >= (1u << 18)) rc = flush_out(w);
    return rc;
}

/* Header plus payload as one record. */
static int emit_record(gf_writer *w, uint32_t type, const unsigned char *payload, uint64_t len)
{
    if (len > GF_MAX_RECORD) return GF_ELIMIT;
    unsigned char h[GF_RECHDR_LEN];
    gf_i_rechdr_put(h, type, len, gf_i_crc(0, payload, len));
    int rc = emit(w, h, sizeof h);
    if (!rc) rc = emit(w, payload, len);
    if (!rc) w->records++;
    return rc;
}

/* The field's quantised values of this frame become the previous frame's,
 * the state delta coding continues from. */
static void delta_advance(gf_writer *w, int field, double quantum)
{
    int64_t *t = w->q[0][field];
    w->q[0][field] = w->q[1][field];
    w->q[1][field] = t;
    w->has_prev[field] = 1;
    w->prev_quantum[field] = quantum;
}

static int fail(gf_writer *w, int rc)
{
    if (rc < 0 && !w->err) w->err = rc;
    return rc;
}

static int check_opts(const gf_write_opts *o)
{
    for (int f = 0; f < GF_NFIELDS; f++) {
        if (o->encoding[f] < 0 || o->encoding[f] >= GF_NENCODINGS) return GF_EINVAL;
        if (o->encoding[f] == GF_ENC_QUANT && !gf_i_quantum_ok(o->quantum[f])) return GF_EINVAL;
    }
    if (o->key_interval < 1 || o->level < 1 || o->level > 9) return GF_EINVAL;
    return GF_OK;
}

int gf_writer_open(gf_writer **wp, int fd, const char *name, const gf_scene *scene,
                   const gf_write_opts *opts)
{
    *wp = NULL;
    gf_write_opts def;
    if (!opts) {
        gf_write_opts_default(&def);
        opts = &def;
    }
    if (!scene || check_opts(opts)) return GF_EINVAL;
    gf_writer *w = calloc(1, sizeof *w);
    if (!w) return GF_ENOMEM;
    w->fd = fd;
    w->name = name;
    w->opts = *opts;

    unsigned char hdr[GF_HEADER_LEN];
    memcpy(hdr, GF_MAGIC, GF_MAGIC_LEN);
    gf_i_put16(hdr + 8, GF_VERSION_MAJOR);
    gf_i_put16(hdr + 10, GF_VERSION_MINOR);
    gf_i_put32(hdr + 12, 0);
    int rc = emit(w, hdr, sizeof hdr);

    size_t tlen = 0;
    char *text = rc ? NULL : gf_scene_to_text(scene, &tlen);
    if (!rc && !text) rc = GF_ENOMEM;
    if (!rc && tlen > GF_MAX_SCENE_TEXT) rc = GF_ELIMIT; /* readers would refuse it */
    if (!rc) {
        unsigned char pre[8];
        gf_i_put64(pre, tlen);
        w->payload.len = 0;
        rc = gf_i_buf_append(&w->payload, pre, 8);
        if (!rc) rc = gf_i_deflate(&w->zs, &w->payload, text, tlen, opts->level);
        if (!rc) rc = emit_record(w, GF_REC_SCENE, w->payload.data, w->payload.len);
    }
    free(text);
    if (rc) {
        gf_writer_abandon(w);
        return rc;
    }
    *wp = w;
    return GF_OK;
}

static int pread_exact(int fd, void *p, size_t n, uint64_t off)
{
    size_t done = 0;
    while (done < n) {
        ssize_t k = pread(fd, (char *)p + done, n - done, (off_t)(off + done));
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return k < 0 ? GF_ESYS : GF_ETRUNC;
        done += (size_t)k;
    }
    return GF_OK;
}

/* Decode the quantised values of frame payload p into the writer's delta
 * state, as a reader would. */
static int absorb_frame(gf_writer *w, const unsigned char *p, size_t len)
{
    uint32_t n = gf_i_get32(p + 16);
    unsigned nblocks = gf_i_get16(p + 20);
    size_t at = GF_FRAME_PREFIX_LEN, m = (size_t)n * 3;
    unsigned seen = 0;
    double *v = malloc(m * sizeof(double) + 1);
    if (!v) return GF_ENOMEM;
    int rc = GF_OK;
    for (unsigned b = 0; b < nblocks && !rc; b++) {
        if (len - at < GF_BLOCKHDR_LEN) {
            rc = GF_EFORMAT;
            break;
        }
        const unsigned char *bh = p + at;
        unsigned field = bh[0], enc = bh[1], width = bh[2];
        int delta = bh[3] & GF_BLOCK_DELTA;
        uint32_t raw = gf_i_get32(bh + 4), comp = gf_i_get32(bh + 8);
        double quantum = gf_i_getf64(bh + 16);
        at += GF_BLOCKHDR_LEN;
        if (field >= GF_NFIELDS || comp > len - at || raw != gf_i_body_len((int)enc, width, n)) {
            rc = GF_EFORMAT;
            break;
        }
        seen |= GF_FIELD_BIT(field);
        if (enc == GF_ENC_QUANT) {
            for (int s = 0; s < 2 && !rc; s++)
                if (!w->q[s][field] && !(w->q[s][field] = malloc(m * sizeof(int64_t) + 1))) rc = GF_ENOMEM;
            if (!rc && delta && !w->has_prev[field]) rc = GF_EFORMAT;
            if (!rc) rc = gf_i_inflate_buf(&w->zs, &w->body, raw, p + at, comp);
            /* q[0] is the previous frame's integers, delta coding's reference:
             * decoded in place */
            if (!rc) rc = gf_i_decode((int)enc, quantum, width, delta, w->body.data, raw, n, w->q[0][field], v);
            if (!rc) {
                w->has_prev[field] = 1;
                w->prev_quantum[field] = quantum;
            }
        } else {
            w->has_prev[field] = 0;
        }
        at += comp;
    }
    for (int k = 0; k < GF_NFIELDS; k++)
        if (!(seen & GF_FIELD_BIT(k))) w->has_prev[k] = 0;
    free(v);
    return rc;
}

int gf_writer_resume(gf_writer **wp, int fd, const char *name, const gf_write_opts *opts, uint64_t bytes,
                     uint32_t crc)
{
    *wp = NULL;
    gf_write_opts def;
    if (!opts) {
        gf_write_opts_default(&def);
        opts = &def;
    }
    if (check_opts(opts)) return GF_EINVAL;
    struct stat st;
    if (fstat(fd, &st)) return GF_ESYS;
    if (!S_ISREG(st.st_mode)) return GF_ENOTSEEK;
    if ((uint64_t)st.st_size < bytes || bytes < GF_HEADER_LEN) return GF_ETRUNC;
    gf_writer *w = calloc(1, sizeof *w);
    if (!w) return GF_ENOMEM;
    w->fd = fd;
    w->name = name;
    w->opts = *opts;
    /* Walk the records: CRC of every byte, counts, index, and the offset of
     * the last key frame, from which the delta state is decoded afterwards. */
    unsigned char hdr[GF_HEADER_LEN];
    int rc = pread_exact(fd, hdr, sizeof hdr, 0);
    if (!rc && memcmp(hdr, GF_MAGIC, GF_MAGIC_LEN)) rc = GF_EMAGIC;
    if (!rc && gf_i_get16(hdr + 8) != GF_VERSION_MAJOR) rc = GF_EVERSION;
    uint32_t run = rc ? 0 : gf_i_crc(0, hdr, sizeof hdr);
    uint64_t off = GF_HEADER_LEN, last_key = 0;
    int have_key = 0;
    while (!rc && off < bytes) {
        unsigned char h[GF_RECHDR_LEN];
        uint32_t type, pcrc;
        uint64_t len;
        rc = pread_exact(fd, h, sizeof h, off);
        if (!rc) rc = gf_i_rechdr_get(h, &type, &len, &pcrc);
        if (!rc && (off + GF_RECHDR_LEN + len > bytes || type == GF_REC_END || type == GF_REC_INDEX))
            rc = GF_EFORMAT; /* not a record boundary of a live stream */
        if (rc) break;
        rc = gf_i_buf_reserve(&w->payload, len);
        if (!rc) rc = pread_exact(fd, w->payload.data, len, off + GF_RECHDR_LEN);
        if (rc) break;
        if (gf_i_crc(0, w->payload.data, len) != pcrc) {
            rc = GF_ECRC;
            break;
        }
        run = gf_i_crc(run, h, sizeof h);
        run = gf_i_crc(run, w->payload.data, len);
        if (type == GF_REC_FRAME) {
            const unsigned char *p = w->payload.data;
            if (len < GF_FRAME_PREFIX_LEN) {
                rc = GF_EFORMAT;
                break;
            }
            unsigned flags = gf_i_get16(p + 22);
            if (flags & GF_FRAME_KEY) {
                last_key = off;
                have_key = 1;
                w->since_key = 0;
            }
            w->since_key++;
            unsigned char e[GF_INDEX_ENTRY_LEN];
            gf_i_put64(e, off);
            memcpy(e + 8, p, 16);
            gf_i_put32(e + 24, flags & GF_FRAME_KEY);
            gf_i_put32(e + 28, (uint32_t)w->records);
            rc = gf_i_buf_append(&w->index, e, sizeof e);
            w->frames++;
            w->last_time = gf_i_getf64(p);
            w->last_step = gf_i_get64(p + 8);
            w->n = gf_i_get32(p + 16);
            w->have_n = 1;
        } else if (type == GF_REC_CHECKPOINT) {
            w->checkpoints++;
        } else if (type == GF_REC_SUBSTRATE) {
            w->substrate_done = 1;
        }
        w->records++;
        off += GF_RECHDR_LEN + len;
    }
    if (!rc && run != crc) rc = GF_ECRC;
    /* Delta state: decode from the last key frame to the last frame. */
    for (uint64_t o = last_key; !rc && have_key && o < bytes;) {
        unsigned char h[GF_RECHDR_LEN];
        uint32_t type, pcrc;
        uint64_t len;
        rc = pread_exact(fd, h, sizeof h, o);
        if (!rc) rc = gf_i_rechdr_get(h, &type, &len, &pcrc);
        if (!rc && type == GF_REC_FRAME) {
            rc = gf_i_buf_reserve(&w->payload, len);
            if (!rc) rc = pread_exact(fd, w->payload.data, len, o + GF_RECHDR_LEN);
            if (!rc) rc = absorb_frame(w, w->payload.data, len);
        }
        o += GF_RECHDR_LEN + len;
    }
    if (!rc && ftruncate(fd, (off_t)bytes)) rc = GF_ESYS;
    if (!rc && lseek(fd, (off_t)bytes, SEEK_SET) < 0) rc = GF_ESYS;
    if (rc) {
        gf_writer_abandon(w);
        return rc;
    }
    w->bytes = bytes;
    w->crc = crc;
    *wp = w;
    return GF_OK;
}

int gf_writer_put_substrate(gf_writer *w, uint32_t n, const double *xy)
{
    if (w->err) return w->err;
    if (w->substrate_done || w->frames || n > GF_MAX_SUBSTRATE) return GF_ESTATE;
    /* Stored as f64 blocks of (x, y, 0) triples would waste a third; use the
     * 2-component layout: u32 n, then deflate of shuffled little-endian xy. */
    size_t m = (size_t)n * 2;
    unsigned char *stage = malloc(m * 8 + 1);
    int rc = stage ? GF_OK : GF_ENOMEM;
    if (!rc) {
        for (size_t i = 0; i < m; i++) {
            uint64_t u;
            memcpy(&u, &xy[i], 8);
            gf_i_put64(stage + 8 * i, u);
        }
        rc = gf_i_buf_reserve(&w->body, m * 8);
    }
    if (!rc) {
        gf_i_shuffle(w->body.data, stage, m, 8);
        unsigned char pre[8];
        gf_i_put32(pre, n);
        gf_i_put32(pre + 4, 0);
        w->payload.len = 0;
        rc = gf_i_buf_append(&w->payload, pre, 8);
        if (!rc) rc = gf_i_deflate(&w->zs, &w->payload, w->body.data, m * 8, w->opts.level);
        if (!rc) rc = emit_record(w, GF_REC_SUBSTRATE, w->payload.data, w->payload.len);
    }
    free(stage);
    if (!rc) w->substrate_done = 1;
    return fail(w, rc);
}


int gf_writer_put_frame(gf_writer *w, const gf_frame *f)
{
    if (w->err) return w->err;
    if (f->n > GF_MAX_PARTICLES || (f->fields & ~GF_ALL_FIELDS)) return GF_EINVAL;
    if (!isfinite(f->time)) return GF_EINVAL;
    if (w->have_n && f->n != w->n) return GF_EINVAL;
    if (w->frames && f->time < w->last_time) return GF_EINVAL;
    if (w->frames && f->time == w->last_time && f->step == w->last_step) return GF_EINVAL; /* a duplicate */
    for (int k = 0; k < GF_NFIELDS; k++)
        if ((f->fields & GF_FIELD_BIT(k)) && !f->data[k]) return GF_EINVAL;
    if (!w->have_n) {
        w->n = f->n;
        w->have_n = 1;
    }
    size_t m = (size_t)f->n * 3;
    int key = w->force_key || w->since_key == 0 || w->since_key >= w->opts.key_interval;

    unsigned nblocks = 0;
    for (int k = 0; k < GF_NFIELDS; k++) nblocks += !!(f->fields & GF_FIELD_BIT(k));
    unsigned char pre[GF_FRAME_PREFIX_LEN];
    gf_i_putf64(pre, f->time);
    gf_i_put64(pre + 8, f->step);
    gf_i_put32(pre + 16, f->n);
    gf_i_put16(pre + 20, (uint16_t)nblocks);
    gf_i_put16(pre + 22, key ? GF_FRAME_KEY : 0);
    w->payload.len = 0;
    int rc = gf_i_buf_append(&w->payload, pre, sizeof pre);

    for (int k = 0; k < GF_NFIELDS && !rc; k++) {
        if (!(f->fields & GF_FIELD_BIT(k))) {
            w->has_prev[k] = 0; /* a gap breaks the delta chain of this field */
            continue;
        }
        int enc = w->opts.encoding[k];
        double quantum = enc == GF_ENC_QUANT ? w->opts.quantum[k] : 0;
        int delta = enc == GF_ENC_QUANT && !key && w->has_prev[k] && w->prev_quantum[k] == quantum;
        if (enc == GF_ENC_QUANT) {
            for (int s = 0; s < 2 && !rc; s++)
                if (!w->q[s][k]) {
                    w->q[s][k] = malloc(m * sizeof(int64_t) + 1);
                    if (!w->q[s][k]) rc = GF_ENOMEM;
                }
            if (rc) break;
        }
        unsigned width = 0;
        rc = gf_i_encode(enc, quantum, f->data[k], f->n, delta ? w->q[0][k] : NULL,
                         w->q[1][k], &w->body, &width);
        if (rc) break;
        size_t at = w->payload.len;
        rc = gf_i_buf_reserve(&w->payload, at + GF_BLOCKHDR_LEN);
        if (rc) break;
        w->payload.len += GF_BLOCKHDR_LEN;
        rc = gf_i_deflate(&w->zs, &w->payload, w->body.data, w->body.len, w->opts.level);
        if (rc) break;
        size_t comp = w->payload.len - at - GF_BLOCKHDR_LEN;
        if (w->body.len > UINT32_MAX || comp > UINT32_MAX) {
            rc = GF_ELIMIT;
            break;
        }
        unsigned char *b = w->payload.data + at;
        b[0] = (unsigned char)k;
        b[1] = (unsigned char)enc;
        b[2] = (unsigned char)width;
        b[3] = delta ? GF_BLOCK_DELTA : 0;
        gf_i_put32(b + 4, (uint32_t)w->body.len);
        gf_i_put32(b + 8, (uint32_t)comp);
        gf_i_put32(b + 12, 0);
        gf_i_putf64(b + 16, quantum);
        if (enc == GF_ENC_QUANT) delta_advance(w, k, quantum);
        else w->has_prev[k] = 0;
    }
    if (!rc) {
        uint64_t offset = w->bytes, record = w->records;
        rc = emit_record(w, GF_REC_FRAME, w->payload.data, w->payload.len);
        if (!rc && w->opts.write_index) {
            unsigned char e[GF_INDEX_ENTRY_LEN];
            gf_i_put64(e, offset);
            gf_i_putf64(e + 8, f->time);
            gf_i_put64(e + 16, f->step);
            gf_i_put32(e + 24, key ? GF_FRAME_KEY : 0);
            gf_i_put32(e + 28, (uint32_t)record);
            rc = gf_i_buf_append(&w->index, e, sizeof e);
        }
    }
    if (rc) {
        /* ERANGE and EINVAL leave the stream as it was: nothing was emitted */
        if (rc == GF_ERANGE) {
            for (int k = 0; k < GF_NFIELDS; k++) w->has_prev[k] = 0;
            return rc;
        }
        return fail(w, rc);
    }
    w->frames++;
    w->last_time = f->time;
    w->last_step = f->step;
    w->since_key = key ? 1 : w->since_key + 1;
    w->force_key = 0;
    return GF_OK;
}

static int name_ok(const char *s)
{
    size_t n = strlen(s);
    if (n < 1 || n > 63) return 0;
    for (size_t i = 0; i < n; i++) {
        char c = s[i];
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '_' || c == '-' || c == '.'))
            return 0;
    }
    return 1;
}

int gf_writer_put_checkpoint(gf_writer *w, double time, uint64_t step, const gf_item *items,
                             size_t nitems)
{
    if (w->err) return w->err;
    if (nitems > 4096) return GF_ELIMIT;
    for (size_t i = 0; i < nitems; i++)
        if (!items[i].name || !name_ok(items[i].name) || (items[i].size && !items[i].data))
            return GF_EINVAL;
    unsigned char pre[24];
    gf_i_putf64(pre, time);
    gf_i_put64(pre + 8, step);
    gf_i_put32(pre + 16, (uint32_t)nitems);
    gf_i_put32(pre + 20, 0);
    w->payload.len = 0;
    int rc = gf_i_buf_append(&w->payload, pre, sizeof pre);
    for (size_t i = 0; i < nitems && !rc; i++) {
        unsigned char ih[1 + 63 + 16];
        size_t nl = strlen(items[i].name);
        ih[0] = (unsigned char)nl;
        memcpy(ih + 1, items[i].name, nl);
        size_t at = w->payload.len + 1 + nl;
        rc = gf_i_buf_append(&w->payload, ih, 1 + nl + 16);
        if (!rc) rc = gf_i_deflate(&w->zs, &w->payload, items[i].data, items[i].size, w->opts.level);
        if (!rc) {
            gf_i_put64(w->payload.data + at, items[i].size);
            gf_i_put64(w->payload.data + at + 8, w->payload.len - at - 16);
        }
    }
    if (!rc) rc = emit_record(w, GF_REC_CHECKPOINT, w->payload.data, w->payload.len);
    if (!rc) w->checkpoints++;
    return fail(w, rc);
}

int gf_writer_put_raw(gf_writer *w, uint32_t type, const void *payload, uint64_t len)
{
    if (w->err) return w->err;
    if (type == GF_REC_SCENE || type == GF_REC_END || type == GF_REC_INDEX || !gf_i_known_type(type))
        return GF_EINVAL;
    const unsigned char *p = payload;
    if (type == GF_REC_FRAME) {
        if (len < GF_FRAME_PREFIX_LEN) return GF_EFORMAT;
        uint64_t offset = w->bytes, record = w->records;
        int rc = emit_record(w, type, p, len);
        if (!rc && w->opts.write_index) {
            unsigned char e[GF_INDEX_ENTRY_LEN];
            gf_i_put64(e, offset);
            memcpy(e + 8, p, 16); /* time and step, as stored */
            gf_i_put32(e + 24, gf_i_get16(p + 22) & GF_FRAME_KEY);
            gf_i_put32(e + 28, (uint32_t)record);
            rc = gf_i_buf_append(&w->index, e, sizeof e);
        }
        if (!rc) {
            w->frames++;
            w->last_time = gf_i_getf64(p);
            w->last_step = gf_i_get64(p + 8);
            /* our own next frame must not delta against frames we did not encode */
            w->force_key = 1;
        }
        return fail(w, rc);
    }
    int rc = emit_record(w, type, p, len);
    if (!rc && type == GF_REC_CHECKPOINT) w->checkpoints++;
    if (!rc && type == GF_REC_SUBSTRATE) w->substrate_done = 1;
    return fail(w, rc);
}

void gf_writer_position(const gf_writer *w, uint64_t *bytes, uint32_t *crc)
{
    if (bytes) *bytes = w->bytes;
    if (crc) *crc = w->crc;
}

int gf_writer_flush(gf_writer *w)
{
    if (w->err) return w->err;
    return fail(w, flush_out(w));
}

int gf_writer_close(gf_writer *w)
{
    int rc = w->err;
    uint64_t index_offset = 0;
    if (!rc && w->opts.write_index && w->frames) {
        index_offset = w->bytes;
        unsigned char pre[16];
        gf_i_put64(pre, w->frames);
        gf_i_put64(pre + 8, w->index.len);
        w->payload.len = 0;
        rc = gf_i_buf_append(&w->payload, pre, sizeof pre);
        if (!rc) rc = gf_i_deflate(&w->zs, &w->payload, w->index.data, w->index.len, w->opts.level);
        if (!rc) rc = emit_record(w, GF_REC_INDEX, w->payload.data, w->payload.len);
    }
    if (!rc) {
        unsigned char e[GF_END_PAYLOAD_LEN];
        gf_i_put64(e, w->records);
        gf_i_put64(e + 8, w->frames);
        gf_i_put64(e + 16, w->checkpoints);
        gf_i_put64(e + 24, index_offset);
        gf_i_put64(e + 32, w->bytes);
        gf_i_put32(e + 40, w->crc);
        gf_i_put32(e + 44, 0);
        rc = emit_record(w, GF_REC_END, e, sizeof e);
    }
    if (!rc) rc = flush_out(w);
    gf_writer_abandon(w);
    return rc;
}

void gf_writer_abandon(gf_writer *w)
{
    if (!w) return;
    gf_i_buf_free(&w->out);
    gf_i_buf_free(&w->payload);
    gf_i_buf_free(&w->body);
    gf_i_buf_free(&w->index);
    gf_i_zs_end(&w->zs);
    for (int s = 0; s < 2; s++)
        for (int k = 0; k < GF_NFIELDS; k++) free(w->q[s][k]);
    free(w);
}

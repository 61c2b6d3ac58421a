/* gf_reader.c -- reading frame streams, one file or several as one trajectory.
 *
 * Bytes are never trusted: every header CRC is checked before its length is
 * believed, payloads are read in bounded pieces so a header that claims
 * gigabytes costs only what the input really holds, and every count is checked
 * against what the payload can contain before anything is allocated for it.
 * Errors are sticky and carry the file, record index and byte offset.
 *
 * Memory follows the bytes that exist: a block is inflated into a buffer that
 * grows with the output really produced, and the arrays of a field's values
 * are taken once its first block has inflated, so a count that claims more
 * than the data hold costs nothing; what a count the data do hold needs
 * (24 bytes per grain per field, gf_reader_want) is named when it cannot be
 * had.
 *
 * Seeking uses the index the writer leaves before the end record; when it is
 * missing or does not match the file (a stale index after the file was
 * changed, or one that is not what it claims: entries out of order, past
 * the index, more than the file can hold), one is rebuilt by walking record
 * headers, which reads 48 bytes per record instead of inflating anything.
 * The entries a seek relies on are checked against the records they name,
 * and so are those it reads on through.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include "gf_internal.h"

typedef struct {
    uint64_t offset;
    double time;
    uint64_t step;
    uint32_t flags;
    uint32_t record;
} index_entry;

struct gf_reader {
    char **paths;
    size_t npaths, cur;     /* files, and which one is open */
    FILE *fp;
    int own;                /* we opened fp's descriptor */
    int seekable;
    const char *name;

    unsigned major, minor;
    uint64_t offset;        /* byte offset of the next record in this file */
    uint64_t record;        /* index of the next record in this file */
    uint64_t rec_offset;    /* start of the record being read */
    uint64_t rec_record;
    uint64_t file_frames, file_checkpoints;
    int index_seen;         /* this file's index record was read ... */
    uint64_t index_offset;  /* ... at this offset, as this record */
    uint64_t index_record;
    gf_i_buf entries;       /* GF_CHECK_INDEX: an index entry per frame of this file */
    gf_i_buf index_payload; /* ... and the index record's payload, compared at the end record */
    uint32_t stream_crc;    /* CRC32 of every byte of this file read so far */
    int crc_valid;          /* cleared by a seek: we skipped bytes */
    int file_ended;

    int err;
    const char *err_name;
    uint64_t err_record, err_offset;
    char detail[256];

    gf_scene *scene;        /* of the first file */
    double *substrate;
    uint32_t nsub;
    uint32_t sub_crc;       /* CRC of the substrate payload, to compare files */

    unsigned want, check;
    gf_i_buf payload, body;
    double *data[GF_NFIELDS];
    int64_t *chain[GF_NFIELDS]; /* quant: the last frame's integers, component-major */
    int has_prev[GF_NFIELDS];
    double prev_quantum[GF_NFIELDS];
    uint32_t n;
    int have_n;
    double last_time;
    uint64_t last_step;
    int have_time;
    double file_first_time; /* first frame time of the current file */
    double prev_file_last_time;
    int prev_file_has_time;

    int gap;                /* records were skipped (gf_reader_resync): frames
                               delta-coded against lost ones are skipped too */
    int held;               /* a record read ahead at open, not yet handled */
    uint32_t held_type;
    uint32_t held_crc_before;
    int pending;            /* a frame decoded by seek, not yet returned */
    gf_frame pending_frame;

    index_entry *index;
    size_t nindex;
    int index_file;         /* which file the index belongs to, -1 none */
    int index_trusted;      /* rebuilt by us, not read from the file */

    gf_i_buf ckpt;          /* decoded checkpoint items */
    gf_reader_stats stats;
    gf_i_zs zs;
};

static int set_err(gf_reader *r, int rc, const char *fmt, const char *arg)
{
    if (rc >= 0 || r->err) return r->err ? r->err : rc;
    r->err = rc;
    r->err_name = r->name;
    r->err_record = r->rec_record;
    r->err_offset = r->rec_offset;
    if (fmt) snprintf(r->detail, sizeof r->detail, fmt, arg ? arg : "");
    return rc;
}

/* Bytes for people: "1.5 GiB", "192 MiB", "3 KiB". */
static void human(char *buf, size_t len, double bytes)
{
    static const char *const unit[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
    int u = 0;
    while (bytes >= 1024 && u < 4) bytes /= 1024, u++;
    snprintf(buf, len, u && bytes < 10 ? "%.1f %s" : "%.0f %s", bytes, unit[u]);
}

/* GF_ENOMEM, the detail saying what needed how much: "WHAT need(s) SIZE". */
static int nomem(gf_reader *r, const char *what, double bytes)
{
    char size[32], d[200];
    human(size, sizeof size, bytes);
    snprintf(d, sizeof d, "%s %s", what, size);
    return set_err(r, GF_ENOMEM, "%s", d);
}

static const char *const field_values[GF_NFIELDS] = {"positions", "velocities", "angular velocities"};
static const char *const field_value[GF_NFIELDS] = {"position", "velocity", "angular velocity"};

/* Read exactly n bytes or say why not: GF_OK, GF_ETRUNC (short), GF_ESYS. */
static int read_exact(gf_reader *r, void *p, size_t n, size_t *got)
{
    size_t k = fread(p, 1, n, r->fp);
    if (got) *got = k;
    if (k == n) return GF_OK;
    return ferror(r->fp) ? GF_ESYS : GF_ETRUNC;
}

static int open_file(gf_reader *r, size_t i)
{
    if (r->fp && r->own) fclose(r->fp);
    r->fp = NULL;
    r->cur = i;
    r->name = r->paths[i];
    r->offset = r->record = r->rec_offset = r->rec_record = 0;
    r->file_frames = r->file_checkpoints = 0;
    r->index_seen = 0;
    r->index_offset = 0;
    r->entries.len = 0;
    r->file_ended = 0;
    r->stream_crc = 0;
    r->crc_valid = 1;
    for (int k = 0; k < GF_NFIELDS; k++) r->has_prev[k] = 0;
    if (!strcmp(r->name, "-")) {
        r->fp = fdopen(dup(0), "rb");
        r->name = "(stdin)";
    } else {
        r->fp = fopen(r->name, "rb");
    }
    if (!r->fp) return set_err(r, GF_ESYS, NULL, NULL);
    r->own = 1;
    return GF_OK;
}

static void check_seekable(gf_reader *r)
{
    struct stat st;
    r->seekable = fstat(fileno(r->fp), &st) == 0 && S_ISREG(st.st_mode);
    if (r->seekable) setvbuf(r->fp, NULL, _IOFBF, 1 << 16);
}

static int read_header(gf_reader *r)
{
    unsigned char h[GF_HEADER_LEN];
    size_t got;
    int rc = read_exact(r, h, sizeof h, &got);
    if (rc == GF_ETRUNC && got < GF_MAGIC_LEN && (got == 0 || !memcmp(h, GF_MAGIC, got)))
        return set_err(r, got ? GF_ETRUNC : GF_EMAGIC, got ? "inside the stream header" : "empty input", NULL);
    if (got >= GF_MAGIC_LEN && memcmp(h, GF_MAGIC, GF_MAGIC_LEN))
        return set_err(r, GF_EMAGIC, NULL, NULL);
    if (got < GF_MAGIC_LEN && memcmp(h, GF_MAGIC, got)) return set_err(r, GF_EMAGIC, NULL, NULL);
    if (rc) return set_err(r, rc, "inside the stream header", NULL);
    r->major = gf_i_get16(h + 8);
    r->minor = gf_i_get16(h + 10);
    if (r->major == 0) {
        char v[64];
        snprintf(v, sizeof v, "format version 0.%u does not exist: the first is 1.0", r->minor);
        return set_err(r, GF_EFORMAT, "stream header: %s", v);
    }
    if (r->major > GF_VERSION_MAJOR) {
        char v[32];
        snprintf(v, sizeof v, "%u.%u", r->major, r->minor);
        return set_err(r, GF_EVERSION, "format %s; this library reads major version 1", v);
    }
    r->stream_crc = gf_i_crc(0, h, sizeof h);
    r->offset = GF_HEADER_LEN;
    return GF_OK;
}

/* Read the next record's header and payload (CRC-checked) into r->payload. */
static int read_record(gf_reader *r, uint32_t *type)
{
    r->rec_offset = r->offset;
    r->rec_record = r->record;
    unsigned char h[GF_RECHDR_LEN];
    size_t got;
    int rc = read_exact(r, h, sizeof h, &got);
    if (rc == GF_ETRUNC)
        return set_err(r, GF_ETRUNC, got ? "inside a record header" : "no end record", NULL);
    if (rc) return set_err(r, rc, NULL, NULL);
    uint64_t len;
    uint32_t crc;
    rc = gf_i_rechdr_get(h, type, &len, &crc);
    if (rc) return set_err(r, rc, rc == GF_ECRC ? "in a record header" : "record length", NULL);
    /* Grow with the data actually read, never by the claimed length alone. */
    r->payload.len = 0;
    while (r->payload.len < len) {
        size_t chunk = len - r->payload.len > (1u << 22) ? (1u << 22) : (size_t)(len - r->payload.len);
        if (gf_i_buf_reserve(&r->payload, r->payload.len + chunk))
            return nomem(r, "reading the record's payload needs", (double)r->payload.len + (double)chunk);
        rc = read_exact(r, r->payload.data + r->payload.len, chunk, &got);
        r->payload.len += got;
        if (rc) return set_err(r, rc, rc == GF_ETRUNC ? "inside a record payload" : NULL, NULL);
    }
    uint32_t pcrc = gf_i_crc(0, r->payload.data, r->payload.len);
    if (pcrc != crc) return set_err(r, GF_ECRC, NULL, NULL);
    if (r->crc_valid) {
        r->stream_crc = gf_i_crc(r->stream_crc, h, sizeof h);
        r->stream_crc = (uint32_t)crc32_combine(r->stream_crc, pcrc, (z_off_t)len);
    }
    r->offset += GF_RECHDR_LEN + len;
    r->record++;
    return GF_OK;
}

static int parse_scene(gf_reader *r, gf_scene **out)
{
    const unsigned char *p = r->payload.data;
    size_t len = r->payload.len;
    if (len < 8) return set_err(r, GF_EFORMAT, "scene record too short", NULL);
    uint64_t tlen = gf_i_get64(p);
    if (tlen > GF_MAX_SCENE_TEXT) {
        char d[96];
        snprintf(d, sizeof d, "scene text length %llu: gframe(5) allows at most %u bytes", (unsigned long long)tlen,
                 GF_MAX_SCENE_TEXT);
        return set_err(r, GF_ELIMIT, "%s", d);
    }
    if (tlen > (uint64_t)(len - 8) * GF_MAX_INFLATE_RATIO + 64) return set_err(r, GF_ELIMIT, "scene text length", NULL);
    gf_i_buf text = {0};
    int rc = gf_i_inflate_buf(&r->zs, &text, tlen, p + 8, len - 8);
    if (!rc) rc = gf_i_buf_append(&text, "", 1);
    if (rc) {
        gf_i_buf_free(&text);
        if (rc == GF_ENOMEM) return nomem(r, "the scene text needs", (double)tlen);
        return set_err(r, rc, "scene text does not inflate", NULL);
    }
    gf_scene *s = gf_scene_new();
    int line = 0;
    rc = s ? gf_scene_from_text(s, (const char *)text.data, tlen, &line) : GF_ENOMEM;
    gf_i_buf_free(&text);
    if (rc) {
        gf_scene_free(s);
        if (rc == GF_ENOMEM) return nomem(r, "the scene's parameters need more than", 3.0 * (double)tlen);
        return set_err(r, rc, "scene text", NULL);
    }
    *out = s;
    return GF_OK;
}

static int parse_substrate(gf_reader *r, double **xy, uint32_t *n)
{
    const unsigned char *p = r->payload.data;
    size_t len = r->payload.len;
    if (len < 8) return set_err(r, GF_EFORMAT, "substrate record too short", NULL);
    uint32_t cnt = gf_i_get32(p);
    size_t raw = (size_t)cnt * 16;
    if (cnt > GF_MAX_SUBSTRATE || raw > (uint64_t)(len - 8) * GF_MAX_INFLATE_RATIO + 64)
        return set_err(r, GF_ELIMIT, "substrate count", NULL);
    /* inflated first (the buffer grows with the data), then the values */
    int rc = gf_i_inflate_buf(&r->zs, &r->body, raw, p + 8, len - 8);
    double *v = rc ? NULL : malloc(raw + 1);
    if (!rc && !v) rc = GF_ENOMEM;
    if (!rc) {
        unsigned char *b = (unsigned char *)v;
        gf_i_unshuffle(b, r->body.data, (size_t)cnt * 2, 8);
        for (size_t i = 0; i < (size_t)cnt * 2; i++) { /* little-endian bytes to doubles, in place */
            uint64_t u = gf_i_get64(b + 8 * i);
            memcpy(&v[i], &u, 8);
        }
    }
    if (rc) {
        free(v);
        if (rc == GF_ENOMEM) {
            char what[96];
            snprintf(what, sizeof what, "%u scatterers need", cnt);
            return nomem(r, what, 2.0 * (double)raw);
        }
        return set_err(r, rc, "substrate", NULL);
    }
    *xy = v;
    *n = cnt;
    return GF_OK;
}

/* After the scene: look one record ahead, so that a substrate is known at
 * open.  Anything else is held and returned first by next_record. */
static int lookahead_substrate(gf_reader *r, int first)
{
    uint32_t crc_before = r->stream_crc;
    uint32_t type;
    int rc = read_record(r, &type);
    if (rc) return rc;
    if (type == GF_REC_SUBSTRATE) {
        uint32_t scrc = gf_i_crc(0, r->payload.data, r->payload.len);
        if (first) {
            rc = parse_substrate(r, &r->substrate, &r->nsub);
            if (rc) return rc;
            r->sub_crc = scrc;
        } else if (!r->substrate || scrc != r->sub_crc) {
            return set_err(r, GF_ESEQUENCE, "substrate differs from the first file's", NULL);
        }
        r->stats.records++;
        return GF_OK;
    }
    if (!first && r->substrate)
        return set_err(r, GF_ESEQUENCE, "no substrate, but the first file has one", NULL);
    r->held = 1;
    r->held_type = type;
    r->held_crc_before = crc_before;
    return GF_OK;
}

/* Header, scene and substrate of the file open on r->fp.  The first file's
 * become the trajectory's; later files must match them. */
static int begin_file(gf_reader *r, int first)
{
    check_seekable(r);
    int rc = read_header(r);
    if (rc) return rc;
    uint32_t type;
    rc = read_record(r, &type);
    if (rc) return rc;
    if (type != GF_REC_SCENE) return set_err(r, GF_EFORMAT, "first record is not a scene", NULL);
    r->stats.records++;
    gf_scene *s = NULL;
    rc = parse_scene(r, &s);
    if (rc) return rc;
    if (first) {
        r->scene = s;
    } else {
        const char *key = NULL;
        char k[128];
        /* an extended run's continuation records a longer time (gframe(5)) */
        static const char *const run_length[] = {"time", NULL};
        int same = gf_scene_same_except(r->scene, s, run_length, &key);
        snprintf(k, sizeof k, "%s", key ? key : "?");
        gf_scene_free(s);
        if (!same) return set_err(r, GF_ESEQUENCE, "scene parameter '%s' differs from the first file's", k);
    }
    return lookahead_substrate(r, first);
}

static int start_file(gf_reader *r, size_t i)
{
    int rc = open_file(r, i);
    if (rc) return rc;
    return begin_file(r, i == 0);
}

static gf_reader *reader_new(void)
{
    gf_reader *r = calloc(1, sizeof *r);
    if (!r) return NULL;
    r->want = GF_ALL_FIELDS;
    r->index_file = -1;
    for (int k = 0; k < GF_NFIELDS; k++) r->stats.encoding[k] = -1;
    return r;
}

int gf_reader_open(gf_reader **rp, const char *const *paths, size_t npaths)
{
    *rp = NULL;
    if (!paths || npaths == 0) return GF_EINVAL;
    gf_reader *r = reader_new();
    if (!r) return GF_ENOMEM;
    *rp = r;
    r->paths = calloc(npaths, sizeof *r->paths);
    if (!r->paths) return set_err(r, GF_ENOMEM, NULL, NULL);
    r->npaths = npaths;
    for (size_t i = 0; i < npaths; i++)
        if (!(r->paths[i] = strdup(paths[i]))) return set_err(r, GF_ENOMEM, NULL, NULL);
    r->name = r->paths[0];
    return start_file(r, 0);
}

int gf_reader_open_fd(gf_reader **rp, int fd, const char *name)
{
    *rp = NULL;
    gf_reader *r = reader_new();
    if (!r) return GF_ENOMEM;
    *rp = r;
    r->paths = calloc(1, sizeof *r->paths);
    if (!r->paths || !(r->paths[0] = strdup(name ? name : "(fd)"))) return set_err(r, GF_ENOMEM, NULL, NULL);
    r->npaths = 1;
    r->name = r->paths[0];
    r->fp = fdopen(dup(fd), "rb");
    if (!r->fp) return set_err(r, GF_ESYS, NULL, NULL);
    r->own = 1;
    r->crc_valid = 1;
    return begin_file(r, 1);
}

void gf_reader_close(gf_reader *r)
{
    if (!r) return;
    if (r->fp && r->own) fclose(r->fp);
    for (size_t i = 0; i < r->npaths; i++) free(r->paths ? r->paths[i] : NULL);
    free(r->paths);
    gf_scene_free(r->scene);
    free(r->substrate);
    gf_i_buf_free(&r->payload);
    gf_i_buf_free(&r->body);
    gf_i_buf_free(&r->ckpt);
    gf_i_buf_free(&r->entries);
    gf_i_buf_free(&r->index_payload);
    gf_i_zs_end(&r->zs);
    for (int k = 0; k < GF_NFIELDS; k++) {
        free(r->data[k]);
        free(r->chain[k]);
    }
    free(r->index);
    free(r);
}

void gf_reader_want(gf_reader *r, unsigned fields)
{
    fields &= GF_ALL_FIELDS;
    /* a chain goes on only where its integers were decoded: a field not
     * decoded (nor followed, GF_CHECK_BLOCKS) loses it, and one decoded
     * anew starts at its next key block */
    for (int k = 0; k < GF_NFIELDS; k++) {
        unsigned bit = GF_FIELD_BIT(k);
        if ((!(fields & bit) && !(r->check & GF_CHECK_BLOCKS)) || ((fields & bit) && !(r->want & bit)))
            r->has_prev[k] = 0;
    }
    r->want = fields;
}

void gf_reader_check(gf_reader *r, unsigned checks)
{
    if (checks & GF_CHECK_VALUES) checks |= GF_CHECK_BLOCKS;
    /* chains of fields not decoded were not followed until now */
    if ((checks & GF_CHECK_BLOCKS) && !(r->check & GF_CHECK_BLOCKS))
        for (int k = 0; k < GF_NFIELDS; k++)
            if (!(r->want & GF_FIELD_BIT(k))) r->has_prev[k] = 0;
    r->check = checks & (GF_CHECK_BLOCKS | GF_CHECK_VALUES | GF_CHECK_INDEX);
}

const gf_scene *gf_reader_scene(const gf_reader *r) { return r->scene; }

uint32_t gf_reader_substrate(const gf_reader *r, const double **xy)
{
    if (xy) *xy = r->substrate;
    return r->nsub;
}

void gf_reader_version(const gf_reader *r, unsigned *major, unsigned *minor)
{
    if (major) *major = r->major;
    if (minor) *minor = r->minor;
}

void gf_reader_where(const gf_reader *r, const char **file, uint64_t *record, uint64_t *offset)
{
    if (file) *file = r->err ? r->err_name : r->name;
    if (record) *record = r->err ? r->err_record : r->rec_record;
    if (offset) *offset = r->err ? r->err_offset : r->rec_offset;
}

const char *gf_reader_detail(const gf_reader *r) { return r->detail; }

void gf_reader_get_stats(const gf_reader *r, gf_reader_stats *s) { *s = r->stats; }

/* After a resync, a frame delta-coded against a frame lost in the damage
 * cannot be decoded: it is counted and skipped (GF_SKIP, not an error). */
#define GF_SKIP 2
static int skip_frame(gf_reader *r, double time)
{
    if (!r->stats.skipped_frames) r->stats.skipped_t0 = time;
    r->stats.skipped_frames++;
    r->stats.skipped_t1 = time;
    for (int k = 0; k < GF_NFIELDS; k++) r->has_prev[k] = 0;
    return GF_SKIP;
}

/* A block's values decoded into the field's arrays, taken at the field's
 * first block, once its data have inflated (the grain count is then backed by
 * bytes that exist), and named by what they need when they cannot be had. */
static int decode_block(gf_reader *r, unsigned field, unsigned enc, unsigned width, int delta, double quantum,
                        uint32_t n)
{
    size_t m = (size_t)n * 3;
    char what[128];
    if (!r->data[field]) {
        r->data[field] = malloc(m * sizeof(double) + 1);
        if (!r->data[field]) {
            snprintf(what, sizeof what, "%u grains' %s need", n, field_values[field]);
            return nomem(r, what, (double)m * sizeof(double));
        }
    }
    if (enc == GF_ENC_QUANT && !r->chain[field]) {
        r->chain[field] = malloc(m * sizeof(int64_t) + 1);
        if (!r->chain[field]) {
            snprintf(what, sizeof what, "the delta chain of %u grains' %s needs", n, field_values[field]);
            return nomem(r, what, (double)m * sizeof(int64_t));
        }
    }
    int rc = gf_i_decode((int)enc, quantum, width, delta, r->body.data, r->body.len, n,
                         enc == GF_ENC_QUANT ? r->chain[field] : NULL, r->data[field]);
    return rc ? set_err(r, GF_EFORMAT, "block values", NULL) : GF_OK;
}

/* Decode the frame in r->payload into r->data; fill f. */
static int parse_frame(gf_reader *r, gf_frame *f)
{
    const unsigned char *p = r->payload.data;
    size_t len = r->payload.len;
    if (len < GF_FRAME_PREFIX_LEN) return set_err(r, GF_EFORMAT, "frame record too short", NULL);
    double time = gf_i_getf64(p);
    uint64_t step = gf_i_get64(p + 8);
    uint32_t n = gf_i_get32(p + 16);
    unsigned nblocks = gf_i_get16(p + 20);
    if (!isfinite(time)) return set_err(r, GF_EFORMAT, "frame time is not finite", NULL);
    if (n > GF_MAX_PARTICLES) return set_err(r, GF_ELIMIT, "particle count", NULL);
    if (nblocks > GF_NFIELDS) return set_err(r, GF_EFORMAT, "too many blocks in a frame", NULL);
    if (r->have_n && n != r->n) return set_err(r, GF_EFORMAT, "particle count changes between frames", NULL);
    if (r->have_time && time < r->last_time) {
        if (r->file_frames == 0) return set_err(r, GF_ESEQUENCE, "time goes back from the previous file", NULL);
        return set_err(r, GF_EFORMAT, "frame time goes back", NULL);
    }
    if (r->file_frames == 0 && r->prev_file_has_time && !(time > r->prev_file_last_time))
        return set_err(r, GF_ESEQUENCE, "its first frame is not later than the previous file's last", NULL);
    if (r->have_time && r->file_frames > 0 && time == r->last_time && step == r->last_step)
        return set_err(r, GF_EFORMAT, "a duplicate frame: the time and step of the frame before it", NULL);
    size_t at = GF_FRAME_PREFIX_LEN;
    unsigned seen = 0;
    size_t m = (size_t)n * 3;
    f->fields = 0;
    for (unsigned b = 0; b < nblocks; b++) {
        if (len - at < GF_BLOCKHDR_LEN) return set_err(r, GF_EFORMAT, "block header past the record", NULL);
        const unsigned char *bh = p + at;
        unsigned field = bh[0], enc = bh[1], width = bh[2], bflags = bh[3];
        uint32_t raw = gf_i_get32(bh + 4), comp = gf_i_get32(bh + 8);
        double quantum = gf_i_getf64(bh + 16);
        at += GF_BLOCKHDR_LEN;
        if (field >= GF_NFIELDS || (seen & GF_FIELD_BIT(field)))
            return set_err(r, GF_EFORMAT, "unknown or repeated field in a frame", NULL);
        seen |= GF_FIELD_BIT(field);
        if (enc >= GF_NENCODINGS) return set_err(r, GF_EFORMAT, "unknown encoding", NULL);
        if (comp > len - at) return set_err(r, GF_EFORMAT, "block data past the record", NULL);
        if (raw != gf_i_body_len((int)enc, width, n) || (enc == GF_ENC_QUANT && (width < 1 || width > 8)))
            return set_err(r, GF_EFORMAT, "block size does not match the particle count", NULL);
        if ((uint64_t)raw > (uint64_t)comp * GF_MAX_INFLATE_RATIO + 64)
            return set_err(r, GF_ELIMIT, "block claims more data than it can hold", NULL);
        int delta = (bflags & GF_BLOCK_DELTA) != 0;
        r->stats.stored_bytes[field] += comp + GF_BLOCKHDR_LEN;
        r->stats.raw_bytes[field] += m * 8;
        r->stats.encoding[field] = (int)enc;
        r->stats.quantum[field] = quantum;
        int wanted = (r->want & GF_FIELD_BIT(field)) != 0;
        if (wanted || (r->check & GF_CHECK_BLOCKS)) {
            if (delta && (!r->has_prev[field] || r->prev_quantum[field] != quantum)) {
                if (r->gap) return skip_frame(r, time);
                return set_err(r, GF_EFORMAT, "delta-coded block without the frame it refers to", NULL);
            }
            int rc = gf_i_inflate_buf(&r->zs, &r->body, raw, p + at, comp);
            if (rc == GF_ENOMEM) {
                char what[128];
                snprintf(what, sizeof what, "inflating a block of %u grains' %s needs", n, field_values[field]);
                return nomem(r, what, (double)raw);
            }
            if (rc) return set_err(r, rc, "block data do not inflate", NULL);
            if ((enc == GF_ENC_QUANT && !gf_i_quantum_ok(quantum)) || (enc != GF_ENC_QUANT && delta))
                return set_err(r, GF_EFORMAT, "block values", NULL);
            size_t bad;
            if ((r->check & GF_CHECK_VALUES) && !gf_i_finite((int)enc, r->body.data, n, &bad)) {
                char d[160];
                snprintf(d, sizeof d, "frame at t = %.9g s: grain %zu's %s %c is not a finite number", time, bad % n,
                         field_value[field], "xyz"[bad / n]);
                return set_err(r, GF_EFORMAT, "%s", d);
            }
            if (wanted) {
                rc = decode_block(r, field, enc, width, delta, quantum, n);
                if (rc) return rc;
                f->fields |= GF_FIELD_BIT(field);
            }
            r->has_prev[field] = enc == GF_ENC_QUANT;
            r->prev_quantum[field] = quantum;
        }
        at += comp;
    }
    if (at != len) return set_err(r, GF_EFORMAT, "trailing bytes in a frame record", NULL);
    for (int k = 0; k < GF_NFIELDS; k++)
        if (!(seen & GF_FIELD_BIT(k))) r->has_prev[k] = 0;
    if ((r->check & GF_CHECK_INDEX) && r->crc_valid) {
        /* the index entry this frame must have (gframe(5), INDX) */
        unsigned char e[GF_INDEX_ENTRY_LEN];
        gf_i_put64(e, r->rec_offset);
        memcpy(e + 8, p, 16); /* time and step, as stored */
        gf_i_put32(e + 24, gf_i_get16(p + 22) & GF_FRAME_KEY);
        gf_i_put32(e + 28, (uint32_t)r->rec_record);
        if (gf_i_buf_append(&r->entries, e, sizeof e))
            return nomem(r, "checking the index needs", (double)r->entries.len + sizeof e);
    }
    r->n = n;
    r->have_n = 1;
    if (r->file_frames == 0) r->file_first_time = time;
    r->last_time = time;
    r->last_step = step;
    r->have_time = 1;
    r->file_frames++;
    r->stats.frames++;
    f->time = time;
    f->step = step;
    f->n = n;
    for (int k = 0; k < GF_NFIELDS; k++) f->data[k] = (f->fields & GF_FIELD_BIT(k)) ? r->data[k] : NULL;
    return GF_OK;
}

/* GF_CHECK_INDEX, at the end record: the index record's payload (kept in
 * r->index_payload) lists exactly the frames read (r->entries).  Errors name
 * the index record. */
static int check_index_record(gf_reader *r)
{
    const unsigned char *p = r->index_payload.data;
    size_t len = r->index_payload.len;
    r->rec_offset = r->index_offset;
    r->rec_record = r->index_record;
    if (len < 16) return set_err(r, GF_EFORMAT, "index record too short", NULL);
    uint64_t cnt = gf_i_get64(p), raw = gf_i_get64(p + 8);
    char d[160];
    if (cnt != r->file_frames) {
        snprintf(d, sizeof d, "the index lists %llu frames, the stream holds %llu", (unsigned long long)cnt,
                 (unsigned long long)r->file_frames);
        return set_err(r, GF_EFORMAT, "%s", d);
    }
    if (raw != cnt * GF_INDEX_ENTRY_LEN || raw > (uint64_t)(len - 16) * GF_MAX_INFLATE_RATIO + 64)
        return set_err(r, GF_EFORMAT, "index entries' length", NULL);
    int rc = gf_i_inflate_buf(&r->zs, &r->body, (size_t)raw, p + 16, len - 16);
    if (rc == GF_ENOMEM) return nomem(r, "checking the index needs", (double)raw);
    if (rc) return set_err(r, rc, "index entries do not inflate", NULL);
    for (uint64_t i = 0; i < cnt; i++) {
        const unsigned char *got = r->body.data + i * GF_INDEX_ENTRY_LEN, *want = r->entries.data + i * GF_INDEX_ENTRY_LEN;
        if (memcmp(got, want, GF_INDEX_ENTRY_LEN)) {
            snprintf(d, sizeof d,
                     "index entry %llu names byte %llu, t = %.9g s; frame %llu of the stream is at byte %llu, t = %.9g s",
                     (unsigned long long)i, (unsigned long long)gf_i_get64(got), gf_i_getf64(got + 8),
                     (unsigned long long)i, (unsigned long long)gf_i_get64(want), gf_i_getf64(want + 8));
            return set_err(r, GF_EFORMAT, "%s", d);
        }
    }
    return GF_OK;
}

static int parse_end(gf_reader *r)
{
    if (r->payload.len != GF_END_PAYLOAD_LEN) return set_err(r, GF_EFORMAT, "end record size", NULL);
    const unsigned char *e = r->payload.data;
    uint64_t records = gf_i_get64(e), frames = gf_i_get64(e + 8), ckpts = gf_i_get64(e + 16);
    uint64_t ioff = gf_i_get64(e + 24), bytes = gf_i_get64(e + 32);
    uint32_t crc = gf_i_get32(e + 40);
    r->stats.end_frames = frames;
    /* our record counter already counts the end record itself */
    if (r->crc_valid && (records != r->record - 1 || frames != r->file_frames ||
                         ckpts != r->file_checkpoints || bytes != r->rec_offset))
        return set_err(r, GF_EFORMAT, "end record counts do not match the stream", NULL);
    if (r->crc_valid && ioff != (r->index_seen ? r->index_offset : 0)) {
        char d[160];
        if (r->index_seen)
            snprintf(d, sizeof d, "the end record puts the index at byte %llu, it is at byte %llu",
                     (unsigned long long)ioff, (unsigned long long)r->index_offset);
        else
            snprintf(d, sizeof d, "the end record puts an index at byte %llu, the stream has none",
                     (unsigned long long)ioff);
        return set_err(r, GF_EFORMAT, "%s", d);
    }
    (void)crc; /* compared by next_record, which knows the CRC before this record */
    r->file_ended = 1;
    r->stats.has_end = 1;
    return GF_OK;
}

/* Next record of the current file; handles substrate/scene placement, end
 * record checks and moving to the next file.  Returns the type in *type. */
static int next_record(gf_reader *r, uint32_t *type, int follow_files)
{
    for (;;) {
        if (r->err) return r->err;
        if (r->file_ended) {
            if (!follow_files || r->cur + 1 >= r->npaths) return GF_END;
            if (r->have_time) {
                r->prev_file_last_time = r->last_time;
                r->prev_file_has_time = 1;
            }
            int rc = start_file(r, r->cur + 1);
            if (rc) return rc;
            continue;
        }
        uint32_t stream_crc_before = r->stream_crc;
        int crc_ok_before = r->crc_valid;
        int rc = GF_OK;
        if (r->held) {
            r->held = 0;
            *type = r->held_type;
            stream_crc_before = r->held_crc_before;
        } else {
            rc = read_record(r, type);
        }
        if (rc) return rc;
        r->stats.records++;
        /* gframe(5): frames and checkpoints, then at most one index, then the end */
        if (r->index_seen && (*type == GF_REC_FRAME || *type == GF_REC_CHECKPOINT || *type == GF_REC_INDEX))
            return set_err(r, GF_EFORMAT,
                           *type == GF_REC_FRAME        ? "a frame record after the index record"
                           : *type == GF_REC_CHECKPOINT ? "a checkpoint record after the index record"
                                                        : "a second index record", NULL);
        switch (*type) {
        case GF_REC_FRAME:
            return GF_OK;
        case GF_REC_INDEX:
            r->index_seen = 1;
            r->index_offset = r->rec_offset;
            r->index_record = r->rec_record;
            r->index_payload.len = 0;
            if ((r->check & GF_CHECK_INDEX) && r->crc_valid &&
                gf_i_buf_append(&r->index_payload, r->payload.data, r->payload.len))
                return nomem(r, "checking the index needs", (double)r->payload.len);
            return GF_OK;
        case GF_REC_CHECKPOINT:
            r->file_checkpoints++;
            r->stats.checkpoints++;
            return GF_OK;
        case GF_REC_SUBSTRATE:
            /* a substrate is only valid right after the scene (read at open) */
            return set_err(r, GF_EFORMAT, "substrate record after frames or repeated", NULL);
        case GF_REC_SCENE:
            return set_err(r, GF_EFORMAT, "a second scene record in one file", NULL);
        case GF_REC_END: {
            rc = parse_end(r);
            if (rc) return rc;
            if ((r->check & GF_CHECK_INDEX) && r->crc_valid && r->index_seen) {
                uint64_t ro = r->rec_offset, rr = r->rec_record;
                if ((rc = check_index_record(r))) return rc;
                r->rec_offset = ro, r->rec_record = rr;
            }
            if (crc_ok_before && r->crc_valid) {
                uint32_t declared = gf_i_get32(r->payload.data + 40);
                if (declared != stream_crc_before)
                    return set_err(r, GF_ECRC, "stream checksum in the end record does not match", NULL);
            }
            /* Trailing bytes after the end record mean something was appended. */
            int c = fgetc(r->fp);
            if (c != EOF) return set_err(r, GF_EFORMAT, "bytes after the end record", NULL);
            *type = GF_REC_END;
            return GF_OK;
        }
        default:
            continue; /* a record type of a newer minor version: skip it */
        }
    }
}

int gf_reader_next_frame(gf_reader *r, gf_frame *f)
{
    if (r->pending) {
        r->pending = 0;
        *f = r->pending_frame;
        return GF_OK;
    }
    for (;;) {
        uint32_t type;
        int rc = next_record(r, &type, 1);
        if (rc) return rc;
        if (type == GF_REC_FRAME) {
            rc = parse_frame(r, f);
            if (rc == GF_SKIP) continue;
            return rc;
        }
        if (type == GF_REC_INDEX) r->stats.has_index = 1;
        /* end of a file: loop to the next, or GF_END */
    }
}

int gf_reader_next_raw(gf_reader *r, uint32_t *type, const void **payload, uint64_t *len)
{
    r->pending = 0;
    int rc;
again:
    rc = next_record(r, type, 0);
    if (rc == GF_END) return rc;
    if (rc) return rc;
    if (*type == GF_REC_END) {
        *payload = r->payload.data;
        *len = r->payload.len;
        return GF_END;
    }
    if (*type == GF_REC_FRAME) {
        gf_frame f;
        rc = parse_frame(r, &f);
        if (rc == GF_SKIP) goto again;
        if (rc) return rc;
    }
    *payload = r->payload.data;
    *len = r->payload.len;
    return GF_OK;
}

int gf_reader_checkpoint(gf_reader *r, const void *payload, uint64_t len, double *time,
                         uint64_t *step, gf_item *items, size_t max, size_t *nitems)
{
    const unsigned char *p = payload;
    if (len < 24) return GF_EFORMAT;
    uint32_t cnt = gf_i_get32(p + 16);
    if (cnt > 4096) return GF_ELIMIT;
    /* First pass: check the layout and size the buffer (names NUL-ended,
     * data 8-byte aligned), bounded by what the payload can hold. */
    size_t at = 24, total = 0;
    for (uint32_t i = 0; i < cnt; i++) {
        if (len - at < 1) return GF_EFORMAT;
        size_t nl = p[at];
        if (nl < 1 || nl > 63 || len - at < 1 + nl + 16) return GF_EFORMAT;
        uint64_t raw = gf_i_get64(p + at + 1 + nl), comp = gf_i_get64(p + at + 1 + nl + 8);
        if (comp > len - at - 1 - nl - 16) return GF_EFORMAT;
        if (raw > comp * GF_MAX_INFLATE_RATIO + 64) return GF_ELIMIT;
        total = ((total + nl + 1 + 7) & ~(size_t)7) + raw;
        at += 1 + nl + 16 + comp;
    }
    if (at != len) return GF_EFORMAT;
    if (gf_i_buf_reserve(&r->ckpt, total + 1)) return GF_ENOMEM;
    /* Second pass: the buffer no longer moves, so pointers are final. */
    at = 24;
    size_t out = 0;
    for (uint32_t i = 0; i < cnt; i++) {
        size_t nl = p[at];
        uint64_t raw = gf_i_get64(p + at + 1 + nl), comp = gf_i_get64(p + at + 1 + nl + 8);
        char *name = (char *)r->ckpt.data + out;
        memcpy(name, p + at + 1, nl);
        name[nl] = 0;
        out = (out + nl + 1 + 7) & ~(size_t)7;
        if (gf_i_inflate(&r->zs, r->ckpt.data + out, raw, p + at + 1 + nl + 16, comp)) return GF_EFORMAT;
        if (i < max) {
            items[i].name = name;
            items[i].data = r->ckpt.data + out;
            items[i].size = raw;
        }
        out += raw;
        at += 1 + nl + 16 + comp;
    }
    *time = gf_i_getf64(p);
    *step = gf_i_get64(p + 8);
    *nitems = cnt;
    return GF_OK;
}

/* ---- Resynchronising after damage --------------------------------------- */

/* Does a record whose 24-byte header is h start at off, in a file of size
 * bytes: header CRC, a known type, a length within the file, and the payload
 * CRC?  Reads the payload into r->payload. */
static int intact_record_at(gf_reader *r, const unsigned char *h, uint64_t off, uint64_t size)
{
    uint32_t type, crc;
    uint64_t len;
    if (gf_i_rechdr_get(h, &type, &len, &crc) || !gf_i_known_type(type) || type == GF_REC_SCENE) return 0;
    if (len > size - off - GF_RECHDR_LEN) return 0;
    if (gf_i_buf_reserve(&r->payload, len) || fseeko(r->fp, (off_t)(off + GF_RECHDR_LEN), SEEK_SET) ||
        fread(r->payload.data, 1, len, r->fp) != len)
        return 0;
    return gf_i_crc(0, r->payload.data, len) == crc;
}

int gf_reader_resync(gf_reader *r, uint64_t *from, uint64_t *to)
{
    if (!r->err) return GF_ESTATE;
    int e = r->err;
    if (e != GF_ECRC && e != GF_ETRUNC && e != GF_EFORMAT && e != GF_ELIMIT && e != GF_EZLIB) return e;
    if (!r->seekable || r->err_name != r->name) return GF_ENOTSEEK;
    struct stat st;
    if (fstat(fileno(r->fp), &st)) return set_err(r, GF_ESYS, NULL, NULL);
    uint64_t size = (uint64_t)st.st_size, start = r->err_offset, found = size;
    if (start < GF_HEADER_LEN) return e; /* the stream header itself */
    /* The damaged record's own header, when intact, says where the next
     * one starts; otherwise scan byte by byte, in chunks. */
    unsigned char h[GF_RECHDR_LEN];
    uint32_t type, crc;
    uint64_t len;
    if (start + GF_RECHDR_LEN <= size && !fseeko(r->fp, (off_t)start, SEEK_SET) &&
        fread(h, 1, sizeof h, r->fp) == sizeof h && !gf_i_rechdr_get(h, &type, &len, &crc) && gf_i_known_type(type) &&
        len <= size - start - GF_RECHDR_LEN) {
        uint64_t next = start + GF_RECHDR_LEN + len;
        if (next + GF_RECHDR_LEN <= size && !fseeko(r->fp, (off_t)next, SEEK_SET) &&
            fread(h, 1, sizeof h, r->fp) == sizeof h && intact_record_at(r, h, next, size))
            found = next;
    }
    enum { CHUNK = 1 << 20 };
    unsigned char *buf = found == size ? malloc(CHUNK + GF_RECHDR_LEN) : NULL;
    if (found == size && !buf) return set_err(r, GF_ENOMEM, NULL, NULL);
    for (uint64_t base = start + 1; found == size && base + GF_RECHDR_LEN <= size; base += CHUNK) {
        size_t want = (size_t)(size - base < CHUNK + GF_RECHDR_LEN ? size - base : CHUNK + GF_RECHDR_LEN);
        if (fseeko(r->fp, (off_t)base, SEEK_SET) || fread(buf, 1, want, r->fp) != want) break;
        for (size_t i = 0; i + GF_RECHDR_LEN <= want && i < CHUNK; i++) {
            if (!gf_i_known_type(gf_i_get32(buf + i))) continue; /* cheap test first */
            if (intact_record_at(r, buf + i, base + i, size)) {
                found = base + i;
                break;
            }
        }
    }
    free(buf);
    *from = start;
    *to = found;
    r->err = 0;
    r->detail[0] = 0;
    r->held = 0;
    r->pending = 0;
    r->crc_valid = 0; /* bytes were skipped: the end record's checksum cannot be checked */
    r->index_seen = 0; /* nor the records' order across the damage */
    r->gap = 1;
    for (int k = 0; k < GF_NFIELDS; k++) r->has_prev[k] = 0;
    r->stats.resyncs++;
    r->stats.lost_bytes += found - start;
    if (found >= size) {
        r->file_ended = 1; /* nothing intact after the damage */
        r->offset = size;
        return GF_END;
    }
    if (fseeko(r->fp, (off_t)found, SEEK_SET)) return set_err(r, GF_ESYS, NULL, NULL);
    r->offset = found;
    r->rec_offset = found;
    return GF_OK;
}

/* ---- Seeking ------------------------------------------------------------ */

/* The least length of a frame record: header and prefix. */
#define FRAME_RECORD_MIN (GF_RECHDR_LEN + GF_FRAME_PREFIX_LEN)

/* Are these entries, read from a file, what an index is (gframe(5), INDX)?
 * Offsets rising by at least a frame record at a time, within the records
 * before the index at ioff; record numbers rising from 1; times finite and
 * never falling, no entry repeating the one before it; flags only the key
 * bit.  In memory, O(entries): the records are checked where a seek relies
 * on them. */
static int index_plausible(const index_entry *ix, uint64_t cnt, uint64_t ioff)
{
    for (uint64_t i = 0; i < cnt; i++) {
        const index_entry *e = &ix[i];
        if (e->offset < GF_HEADER_LEN + GF_RECHDR_LEN || e->offset > ioff - FRAME_RECORD_MIN || e->record == 0 ||
            !isfinite(e->time) || (e->flags & ~GF_FRAME_KEY))
            return 0;
        if (i == 0) continue;
        const index_entry *d = &ix[i - 1];
        if (e->offset < d->offset + FRAME_RECORD_MIN || e->record <= d->record || e->time < d->time ||
            (e->time == d->time && e->step == d->step))
            return 0;
    }
    return 1;
}

static int load_index_from_end(gf_reader *r, off_t size)
{
    if (size < GF_HEADER_LEN + GF_END_RECORD_LEN) return GF_EFORMAT;
    unsigned char e[GF_END_RECORD_LEN];
    if (fseeko(r->fp, size - GF_END_RECORD_LEN, SEEK_SET) || fread(e, 1, sizeof e, r->fp) != sizeof e)
        return GF_EFORMAT;
    uint32_t type, crc;
    uint64_t len;
    if (gf_i_rechdr_get(e, &type, &len, &crc) || type != GF_REC_END || len != GF_END_PAYLOAD_LEN ||
        gf_i_crc(0, e + GF_RECHDR_LEN, GF_END_PAYLOAD_LEN) != crc)
        return GF_EFORMAT;
    uint64_t frames = gf_i_get64(e + GF_RECHDR_LEN + 8);
    uint64_t ioff = gf_i_get64(e + GF_RECHDR_LEN + 24);
    uint64_t before = gf_i_get64(e + GF_RECHDR_LEN + 32);
    if (before != (uint64_t)size - GF_END_RECORD_LEN || ioff == 0 || ioff >= before) return GF_EFORMAT;
    unsigned char h[GF_RECHDR_LEN];
    if (fseeko(r->fp, (off_t)ioff, SEEK_SET) || fread(h, 1, sizeof h, r->fp) != sizeof h) return GF_EFORMAT;
    if (gf_i_rechdr_get(h, &type, &len, &crc) || type != GF_REC_INDEX || len < 16 || ioff + GF_RECHDR_LEN + len != before)
        return GF_EFORMAT;
    /* every entry names a frame record before the index: no more entries
     * than such records fit there, whatever the count claims */
    if (frames > (ioff - GF_HEADER_LEN) / FRAME_RECORD_MIN) return GF_EFORMAT;
    unsigned char *pl = malloc(len);
    if (!pl) return GF_ENOMEM;
    int rc = GF_EFORMAT;
    if (fread(pl, 1, len, r->fp) == len && gf_i_crc(0, pl, len) == crc) {
        uint64_t cnt = gf_i_get64(pl), raw = gf_i_get64(pl + 8);
        if (cnt == frames && raw == cnt * GF_INDEX_ENTRY_LEN && raw <= (len - 16) * GF_MAX_INFLATE_RATIO + 64) {
            unsigned char *ent = malloc(raw + 1);
            index_entry *ix = malloc(cnt * sizeof *ix + 1);
            if (ent && ix && !gf_i_inflate(&r->zs, ent, raw, pl + 16, len - 16)) {
                for (uint64_t i = 0; i < cnt; i++) {
                    const unsigned char *q = ent + i * GF_INDEX_ENTRY_LEN;
                    ix[i].offset = gf_i_get64(q);
                    ix[i].time = gf_i_getf64(q + 8);
                    ix[i].step = gf_i_get64(q + 16);
                    ix[i].flags = gf_i_get32(q + 24);
                    ix[i].record = gf_i_get32(q + 28);
                }
                if (index_plausible(ix, cnt, ioff)) {
                    free(r->index);
                    r->index = ix;
                    r->nindex = cnt;
                    ix = NULL;
                    rc = GF_OK;
                }
            } else if (!ent || !ix) {
                rc = GF_ENOMEM;
            }
            free(ent);
            free(ix);
        }
    }
    free(pl);
    return rc;
}

/* Does entry e point at a frame record with that time, step and key flag? */
static int entry_valid(gf_reader *r, const index_entry *e)
{
    unsigned char h[GF_RECHDR_LEN + GF_FRAME_PREFIX_LEN];
    uint32_t type, crc;
    uint64_t len;
    if (fseeko(r->fp, (off_t)e->offset, SEEK_SET) || fread(h, 1, sizeof h, r->fp) != sizeof h) return 0;
    if (gf_i_rechdr_get(h, &type, &len, &crc) || type != GF_REC_FRAME) return 0;
    const unsigned char *p = h + GF_RECHDR_LEN;
    return gf_i_getf64(p) == e->time && gf_i_get64(p + 8) == e->step &&
           (gf_i_get16(p + 22) & GF_FRAME_KEY) == (e->flags & GF_FRAME_KEY);
}

/* Are entries a and a + 1 consecutive frames: from a's record to b's, only
 * records that are not frames (checkpoints), the record numbers agreeing? */
static int span_valid(gf_reader *r, size_t a)
{
    const index_entry *e = &r->index[a], *next = &r->index[a + 1];
    uint64_t off = e->offset, rec = e->record;
    for (int first = 1; off < next->offset; first = 0) {
        unsigned char h[GF_RECHDR_LEN];
        uint32_t type, crc;
        uint64_t len;
        if (fseeko(r->fp, (off_t)off, SEEK_SET) || fread(h, 1, sizeof h, r->fp) != sizeof h) return 0;
        if (gf_i_rechdr_get(h, &type, &len, &crc) || type == GF_REC_END || type == GF_REC_INDEX ||
            (type == GF_REC_FRAME) != first)
            return 0;
        off += GF_RECHDR_LEN + len;
        rec++;
    }
    return off == next->offset && rec == next->record;
}

/* Walk record headers from the first record after the header; frames become
 * index entries.  Stops quietly at damage: what precedes it is still good. */
static int rebuild_index(gf_reader *r)
{
    size_t cap = 1024, cnt = 0;
    index_entry *ix = malloc(cap * sizeof *ix);
    if (!ix) return GF_ENOMEM;
    uint64_t off = GF_HEADER_LEN;
    uint32_t rec = 0;
    for (;;) {
        unsigned char h[GF_RECHDR_LEN + GF_FRAME_PREFIX_LEN];
        uint32_t type, crc;
        uint64_t len;
        if (fseeko(r->fp, (off_t)off, SEEK_SET) || fread(h, 1, GF_RECHDR_LEN, r->fp) != GF_RECHDR_LEN) break;
        if (gf_i_rechdr_get(h, &type, &len, &crc) || type == GF_REC_END) break;
        if (type == GF_REC_FRAME) {
            if (len < GF_FRAME_PREFIX_LEN ||
                fread(h + GF_RECHDR_LEN, 1, GF_FRAME_PREFIX_LEN, r->fp) != GF_FRAME_PREFIX_LEN)
                break;
            if (cnt == cap) {
                index_entry *n2 = realloc(ix, 2 * cap * sizeof *ix);
                if (!n2) {
                    free(ix);
                    return GF_ENOMEM;
                }
                ix = n2;
                cap *= 2;
            }
            const unsigned char *p = h + GF_RECHDR_LEN;
            ix[cnt].offset = off;
            ix[cnt].time = gf_i_getf64(p);
            ix[cnt].step = gf_i_get64(p + 8);
            ix[cnt].flags = gf_i_get16(p + 22) & GF_FRAME_KEY;
            ix[cnt].record = rec;
            cnt++;
        }
        off += GF_RECHDR_LEN + len;
        rec++;
    }
    free(r->index);
    r->index = ix;
    r->nindex = cnt;
    r->index_trusted = 1;
    return GF_OK;
}

static int ensure_index(gf_reader *r)
{
    if (r->index_file == (int)r->cur) return GF_OK;
    struct stat st;
    if (fstat(fileno(r->fp), &st)) return GF_ESYS;
    int rc = load_index_from_end(r, st.st_size);
    r->index_trusted = 0;
    if (!rc && r->nindex > 0 && (!entry_valid(r, &r->index[0]) || !entry_valid(r, &r->index[r->nindex - 1])))
        rc = GF_EFORMAT;
    if (rc) rc = rebuild_index(r);
    /* back to where reading was, whatever the index search touched */
    if (fseeko(r->fp, (off_t)r->offset, SEEK_SET)) return GF_ESYS;
    if (rc) return rc;
    r->index_file = (int)r->cur;
    return GF_OK;
}

int gf_reader_seek_time(gf_reader *r, double t)
{
    if (r->err) return r->err;
    double slack = 1e-9 * fmax(1.0, fabs(t));
    if (r->pending && r->pending_frame.time >= t - slack) return GF_OK;
    r->pending = 0;
    if (!r->seekable) {
        gf_frame f;
        for (;;) {
            int rc = gf_reader_next_frame(r, &f);
            if (rc) return rc;
            if (f.time >= t - slack) break;
        }
        r->pending = 1;
        r->pending_frame = f;
        return GF_OK;
    }
    for (;;) {
        int rc = ensure_index(r);
        if (rc) return set_err(r, rc, "building the frame index", NULL);
        size_t i = 0;
        while (i < r->nindex && r->index[i].time < t - slack) i++;
        if (i == r->nindex && r->cur + 1 < r->npaths) {
            /* the whole file is before t: go to the next one */
            if (r->nindex) {
                r->last_time = r->index[r->nindex - 1].time;
                r->have_time = 1;
                r->prev_file_last_time = r->last_time;
                r->prev_file_has_time = 1;
            }
            rc = start_file(r, r->cur + 1);
            if (rc) return rc;
            continue;
        }
        if (i == r->nindex) {
            /* past the end: leave the reader where it is, reading on gives
             * the remaining frames (none) and the end */
            gf_frame f;
            for (;;) {
                rc = gf_reader_next_frame(r, &f);
                if (rc) return rc;
                if (f.time >= t - slack) break;
            }
            r->pending = 1;
            r->pending_frame = f;
            return GF_OK;
        }
        size_t k = i;
        while (k > 0 && !(r->index[k].flags & GF_FRAME_KEY)) k--;
        if (!r->index_trusted) {
            /* an index read from the file may be stale or lie: check the
             * entries we rely on, rebuild from the records if one does.
             * Frame i must be what it says, and so must the key frame k we
             * start from; the frames from k to i are checked as they are
             * read; when i is that key frame, the frame before it must be
             * what it says too, and right before it. */
            int good = entry_valid(r, &r->index[k]) && entry_valid(r, &r->index[i]) &&
                       (k < i || i == 0 || (entry_valid(r, &r->index[i - 1]) && span_valid(r, i - 1)));
            if (fseeko(r->fp, (off_t)r->offset, SEEK_SET)) return set_err(r, GF_ESYS, NULL, NULL);
            if (!good) {
                rc = rebuild_index(r);
                if (fseeko(r->fp, (off_t)r->offset, SEEK_SET)) return set_err(r, GF_ESYS, NULL, NULL);
                if (rc) return set_err(r, rc, "building the frame index", NULL);
                continue;
            }
        }
        /* Reading on is right when the target is ahead and no key frame lies
         * between here and it (our decoding state is then what it needs). */
        int forward = r->index[i].offset >= r->offset && r->index[k].offset < r->offset;
        if (!forward) {
            r->held = 0;
            if (fseeko(r->fp, (off_t)r->index[k].offset, SEEK_SET)) return set_err(r, GF_ESYS, NULL, NULL);
            r->offset = r->index[k].offset;
            r->record = r->index[k].record;
            r->crc_valid = 0;
            r->file_frames = k; /* frames before this one in the file */
            r->have_time = 0;
            r->index_seen = 0;
            for (int f2 = 0; f2 < GF_NFIELDS; f2++) r->has_prev[f2] = 0;
        }
        gf_frame f;
        size_t file = r->cur;
        int lied = 0;
        for (;;) {
            uint64_t j = r->file_frames; /* the entry of the frame read next */
            rc = gf_reader_next_frame(r, &f);
            if (rc) return rc;
            if (!r->index_trusted && r->cur == file &&
                (j >= r->nindex || r->rec_offset != r->index[j].offset || f.time != r->index[j].time)) {
                lied = 1; /* the index does not list the frames read through */
                break;
            }
            if (f.time >= t - slack) break;
        }
        if (lied) {
            rc = rebuild_index(r);
            if (fseeko(r->fp, (off_t)r->offset, SEEK_SET)) return set_err(r, GF_ESYS, NULL, NULL);
            if (rc) return set_err(r, rc, "building the frame index", NULL);
            continue;
        }
        r->pending = 1;
        r->pending_frame = f;
        return GF_OK;
    }
}

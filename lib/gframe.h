/* gframe.h -- the granular frame-stream library.
 *
 * Every granular program reads and writes one format: a stream of typed,
 * self-delimiting records (scene, substrate, frame, checkpoint, index, end),
 * each with its length and a CRC32, payloads deflate-compressed, little-endian
 * whatever the machine.  The byte layout is specified in gframe(5); this header
 * is the reference for the API.
 *
 * Design choices:
 *  - Handles are opaque and sit on an open file descriptor, so pipes, files
 *    and tests look alike.  Writing never seeks; reading seeks only when asked
 *    to jump (gf_reader_seek_time) and the descriptor is seekable.
 *  - Each per-particle field of a frame is its own compressed block: a reader
 *    told it wants only positions never inflates velocities.
 *  - The library never prints, exits or aborts.  Every call returns GF_OK (0),
 *    a positive normal event (GF_END) or a negative error code; gf_strerror()
 *    turns a code into text, gf_reader_where() says where a reader failed.
 *
 * Known limits: at most GF_MAX_PARTICLES particles and GF_MAX_RECORD bytes per
 * record; particles keep their identity (index) and count for a whole stream.
 */
#ifndef GFRAME_H
#define GFRAME_H

#include <stddef.h>
#include <stdint.h>

#define GF_VERSION_MAJOR 1 /* format major: readers refuse a newer major */
#define GF_VERSION_MINOR 0 /* format minor: readers accept any minor */
#define GF_LIB_VERSION "0.1.0"

#define GF_MAX_PARTICLES (1u << 26)        /* 67 million grains */
#define GF_MAX_RECORD ((uint64_t)1 << 32)  /* 4 GiB, a sanity bound */
#define GF_MAX_SUBSTRATE (1u << 26)
#define GF_MAX_SCENE_TEXT (1u << 24)       /* 16 MiB of scene text (gframe(5)) */

/* Return codes. */
enum {
    GF_OK = 0,
    GF_END = 1,          /* clean end of stream (end record seen) */
    GF_ESYS = -1,        /* system call failed; errno holds why */
    GF_ENOMEM = -2,      /* out of memory */
    GF_EMAGIC = -3,      /* not a gframe stream */
    GF_EVERSION = -4,    /* newer major format version than this library */
    GF_ETRUNC = -5,      /* stream ends inside a record or without an end record */
    GF_ECRC = -6,        /* CRC mismatch: damaged record */
    GF_EFORMAT = -7,     /* malformed record content */
    GF_ELIMIT = -8,      /* a size beyond the library's sane bounds */
    GF_EZLIB = -9,       /* zlib failed to deflate or inflate */
    GF_EINVAL = -10,     /* invalid argument from the caller */
    GF_ERANGE = -11,     /* value not representable in the chosen encoding */
    GF_EPIPE = -12,      /* the reader of our output went away */
    GF_ESEQUENCE = -13,  /* files given as one trajectory do not belong together */
    GF_ENOTSEEK = -14,   /* operation needs a seekable file */
    GF_ESTATE = -15,     /* call not valid in this state (e.g. after an error) */
};

/* What a code means, as a short phrase ("bad CRC: damaged record"). */
const char *gf_strerror(int code);

/* ---- Per-particle fields and their encodings --------------------------- */

/* Each field holds 3 doubles per particle, laid out x0 y0 z0 x1 y1 z1 ... */
enum gf_field {
    GF_POS = 0,   /* unwrapped position, cm */
    GF_VEL = 1,   /* velocity, cm/s */
    GF_OMEGA = 2, /* angular velocity, rad/s */
    GF_NFIELDS = 3
};
#define GF_FIELD_BIT(f) (1u << (f))
#define GF_ALL_FIELDS ((1u << GF_NFIELDS) - 1)

enum gf_encoding {
    GF_ENC_F64 = 0,   /* lossless IEEE double, byte-shuffled then deflated */
    GF_ENC_F32 = 1,   /* IEEE float (relative precision 6e-8) */
    GF_ENC_QUANT = 2, /* fixed point: integer multiples of a quantum,
                         delta-coded against the previous frame between key
                         frames; |error| <= quantum / 2 */
    GF_NENCODINGS = 3
};

/* Field and encoding names ("pos", "vel", "omega"; "f64", "f32", "quant"). */
const char *gf_field_name(int field);
const char *gf_encoding_name(int encoding);
/* Name to number; returns the number or GF_EINVAL. */
int gf_field_from_name(const char *name);
int gf_encoding_from_name(const char *name);
/* Parse a comma-separated field list ("pos,vel") into a mask; GF_EINVAL if a
 * name is unknown.  "all" means every field. */
int gf_fields_from_list(const char *list, unsigned *mask);

/* ---- Scene: parameters and history ------------------------------------- */

/* A scene is an ordered set of `key = value` parameters (every parameter that
 * produced the stream) plus history lines, one per program that produced or
 * transformed the stream.  Keys are [A-Za-z0-9_.-]+; `_` and `-` are the same
 * (stored as `-`).  Values are single-line text. */
typedef struct gf_scene gf_scene;

/* New empty scene; NULL when out of memory. */
gf_scene *gf_scene_new(void);
void gf_scene_free(gf_scene *s);
/* Deep copy; NULL when out of memory. */
gf_scene *gf_scene_dup(const gf_scene *s);
/* Set (replace) a parameter.  GF_EINVAL for a bad key or a value with a newline. */
int gf_scene_set(gf_scene *s, const char *key, const char *value);
/* Set a number printed with enough digits to be read back exactly. */
int gf_scene_set_double(gf_scene *s, const char *key, double value);
/* The value of key, or NULL when absent.  Valid until the scene changes. */
const char *gf_scene_get(const gf_scene *s, const char *key);
/* Parse key as a finite double: GF_OK, GF_END when absent, GF_EFORMAT when not
 * a number. */
int gf_scene_get_double(const gf_scene *s, const char *key, double *value);
/* Parameter count and the i-th key and value (0 <= i < count). */
size_t gf_scene_count(const gf_scene *s);
const char *gf_scene_key(const gf_scene *s, size_t i);
const char *gf_scene_value(const gf_scene *s, size_t i);
/* Append a history line: "PROG VERSION TIME: ARGV..." with TIME in UTC ISO 8601. */
int gf_scene_add_history(gf_scene *s, const char *prog, const char *version,
                         int argc, char *const argv[]);
size_t gf_scene_history_count(const gf_scene *s);
const char *gf_scene_history(const gf_scene *s, size_t i);
/* 1 when both scenes hold the same parameters (history ignored), else 0.
 * When they differ and key is not NULL, *key names the first differing key. */
int gf_scene_same(const gf_scene *a, const gf_scene *b, const char **key);
/* The same, but keys listed in skip (a NULL-terminated list, or NULL) are
 * not compared: the reader joins files whose scenes differ only in "time",
 * the recorded length, which extending a run changes (gframe(5)). */
int gf_scene_same_except(const gf_scene *a, const gf_scene *b, const char *const *skip, const char **key);
/* The scene as text (parameters, then `history: ...` lines), as stored in the
 * scene record.  Caller frees.  NULL when out of memory. */
char *gf_scene_to_text(const gf_scene *s, size_t *len);
/* Parse that text.  Lines `key = value`, `history: ...`, blank lines and lines
 * starting with `#` are accepted; anything else is GF_EFORMAT and, when line
 * is not NULL, *line is set to the 1-based line number. */
int gf_scene_from_text(gf_scene *s, const char *text, size_t len, int *line);

/* ---- Frames ------------------------------------------------------------ */

/* One frame: time, step and the fields in `fields` (mask of GF_FIELD_BIT).
 * Arrays hold 3 n doubles.  Writers read them; readers fill them (the arrays
 * then belong to the reader and stay valid until its next call). */
typedef struct {
    double time;
    uint64_t step;
    uint32_t n;
    unsigned fields;
    double *data[GF_NFIELDS];
} gf_frame;

/* ---- Writer ------------------------------------------------------------ */

typedef struct {
    int encoding[GF_NFIELDS]; /* per field, enum gf_encoding */
    double quantum[GF_NFIELDS]; /* GF_ENC_QUANT step per field (> 0) */
    unsigned key_interval;    /* a key frame every this many frames (>= 1) */
    int level;                /* deflate level 1..9 */
    int write_index;          /* leave a frame index before the end record */
} gf_write_opts;

/* Default quanta of the quant encoding: small enough that D, T_g and g(r) of
 * a simulated trajectory change by less than 1e-5 relative (measured: see
 * gframe(5) and the README), which is far below their statistical error. */
#define GF_QUANTUM_POS 1e-8   /* cm */
#define GF_QUANTUM_VEL 1e-7   /* cm/s */
#define GF_QUANTUM_OMEGA 1e-6 /* rad/s */
#define GF_XSTR(x) GF_STR_(x)
#define GF_STR_(x) #x

/* The defaults: every field quant at the quanta above, a key frame every 100
 * frames, deflate level 6, index on. */
void gf_write_opts_default(gf_write_opts *o);

typedef struct gf_writer gf_writer;

/* Start a stream on fd (not closed by the writer; the caller owns it).  name is
 * used in no message by the library, but kept for gf_writer_name().  Writes the
 * header and the scene record.  GF_OK, or an error with *w set to NULL
 * (GF_ELIMIT for a scene whose text is longer than GF_MAX_SCENE_TEXT). */
int gf_writer_open(gf_writer **w, int fd, const char *name, const gf_scene *scene,
                   const gf_write_opts *opts);
/* Continue a stream file left by an earlier writer with the same options
 * (after an interruption or a crash): check that its first `bytes` bytes
 * have CRC32 `crc` (GF_ECRC otherwise, the file untouched), cut the file
 * there, and rebuild the writer's whole state from those records (counts,
 * index, delta coding), so the stream goes on exactly as if never stopped.
 * `bytes` must be a record boundary, as gf_writer_position gives after a
 * flush.  fd: a regular file opened for reading and writing. */
int gf_writer_resume(gf_writer **w, int fd, const char *name, const gf_write_opts *opts, uint64_t bytes,
                     uint32_t crc);
/* Substrate record: n scatterer centres (x, y) in xy[2 n], cm, stored
 * losslessly.  At most one, before the first frame. */
int gf_writer_put_substrate(gf_writer *w, uint32_t n, const double *xy);
/* Frame record with the fields f->fields (others are not stored).  Particle
 * count must match the first frame's.  Time must not decrease, and a frame
 * must not repeat the previous one's time and step (a duplicate): GF_EINVAL.
 * GF_ERANGE, the stream unchanged, for a value the field's encoding cannot
 * hold: one that is not finite (gframe(5): values are finite numbers), beyond
 * the float range for f32, too large for the quantum for quant. */
int gf_writer_put_frame(gf_writer *w, const gf_frame *f);

/* A checkpoint: a time, a step, and named binary items the program defines. */
typedef struct {
    const char *name;   /* [A-Za-z0-9_.-]{1,63} */
    const void *data;
    uint64_t size;
} gf_item;
int gf_writer_put_checkpoint(gf_writer *w, double time, uint64_t step,
                             const gf_item *items, size_t nitems);
/* Copy one record verbatim, as read by gf_reader_next_raw (used to salvage
 * damaged streams).  Frame and substrate records keep the index right. */
int gf_writer_put_raw(gf_writer *w, uint32_t type, const void *payload, uint64_t len);
/* Bytes written so far and the CRC32 of all of them: the checksum a checkpoint
 * keeps of the output it has seen. */
void gf_writer_position(const gf_writer *w, uint64_t *bytes, uint32_t *crc);
/* Push buffered bytes to the descriptor (no fsync). */
int gf_writer_flush(gf_writer *w);
/* Write the index (if asked) and the end record, flush, free.  The handle is
 * gone whatever the result.  GF_OK, or the first error seen. */
int gf_writer_close(gf_writer *w);
/* Free without writing the end record (the stream stays truncated, e.g. after
 * a write error). */
void gf_writer_abandon(gf_writer *w);

/* ---- Reader ------------------------------------------------------------ */

typedef struct gf_reader gf_reader;

/* Record types as stored (gframe(5)). */
enum gf_record_type {
    GF_REC_SCENE = 0x4e454353,      /* "SCEN" */
    GF_REC_SUBSTRATE = 0x53425553,  /* "SUBS" */
    GF_REC_FRAME = 0x4d415246,      /* "FRAM" */
    GF_REC_CHECKPOINT = 0x504b4843, /* "CHKP" */
    GF_REC_INDEX = 0x58444e49,      /* "INDX" */
    GF_REC_END = 0x20444e45         /* "END " */
};

/* Open a reader over the files paths[0..npaths-1], read in order as one
 * trajectory ("-" is stdin).  Reads each header and the first file's scene and
 * substrate.  On error *r is still set (so gf_reader_where can tell where) and
 * must be freed with gf_reader_close. */
int gf_reader_open(gf_reader **r, const char *const *paths, size_t npaths);
/* Open over an already open descriptor (not closed by the reader). */
int gf_reader_open_fd(gf_reader **r, int fd, const char *name);
/* Free; closes descriptors the reader opened. */
void gf_reader_close(gf_reader *r);

/* Fields to decode; others are skipped without inflating.  Default: all.
 * Memory: a reader decoding a field of N grains holds 24 N bytes of its
 * values, 24 N more for the delta chain of a quant field, and one block's
 * inflated bytes, taken when the first frame's blocks have inflated (never
 * on a declared count alone); when it cannot get them it fails GF_ENOMEM,
 * gf_reader_detail saying what needed how much. */
void gf_reader_want(gf_reader *r, unsigned fields);
/* What to check beyond what reading needs (gframe verify, recover), a mask:
 *  GF_CHECK_BLOCKS every block of every field is inflated and its length
 *                  checked, and each quant field's delta chain followed,
 *                  whether the field is decoded (gf_reader_want) or not;
 *  GF_CHECK_VALUES also, f64 and f32 blocks hold finite values only
 *                  (gframe(5)): GF_EFORMAT naming the grain otherwise;
 *  GF_CHECK_INDEX  the index record lists exactly the frames read (offset,
 *                  time, step, key flag, record number): GF_EFORMAT otherwise.
 * Memory: one block's inflated bytes, and 32 bytes per frame for
 * GF_CHECK_INDEX; nothing is decoded for fields not wanted.  Default 0. */
#define GF_CHECK_BLOCKS 1u
#define GF_CHECK_VALUES 2u
#define GF_CHECK_INDEX 4u
void gf_reader_check(gf_reader *r, unsigned checks);
/* The scene of the trajectory (of its first file).  Never NULL after a
 * successful open. */
const gf_scene *gf_reader_scene(const gf_reader *r);
/* The substrate: count and a pointer to 2 n doubles (NULL when none). */
uint32_t gf_reader_substrate(const gf_reader *r, const double **xy);
/* Format version of the current file. */
void gf_reader_version(const gf_reader *r, unsigned *major, unsigned *minor);

/* Next frame.  GF_OK with *f filled (fields = wanted & stored), GF_END after
 * the last file's end record, or an error.  Checkpoint and index records are
 * skipped.  After an error further calls return the same error. */
int gf_reader_next_frame(gf_reader *r, gf_frame *f);
/* Jump to the first frame with time >= t (minus a relative 1e-9 slack): on a
 * seekable file by the index (read at the end, or rebuilt by scanning record
 * headers when missing, stale or not what it claims: gframe(5), INDX),
 * on a pipe by reading forward.  Frames are
 * still decoded exactly (delta frames from their key frame).  Then
 * gf_reader_next_frame returns that frame. */
int gf_reader_seek_time(gf_reader *r, double t);
/* Only for the current file's records as they come: the next record's type,
 * payload and length, undecoded (payload belongs to the reader).  GF_END after
 * the end record.  A checkpoint's items are decoded by gf_reader_checkpoint. */
int gf_reader_next_raw(gf_reader *r, uint32_t *type, const void **payload, uint64_t *len);
/* After a damage error (GF_ECRC, GF_ETRUNC, GF_EFORMAT, GF_ELIMIT, GF_EZLIB)
 * in a regular file: clear it and go on at the next intact record, the first
 * offset after the damaged record's start where a record header with a good
 * CRC, a known type and a length within the file begins and whose payload
 * has its CRC (when the damaged record's own header is intact, the record
 * right after it is tried first).  [*from, *to) gets the bytes skipped.
 * GF_OK, reading then goes on there; GF_END when nothing intact follows (the
 * bytes to the end of the file are lost); GF_ENOTSEEK on a pipe; GF_ESTATE
 * without an error; any other error as it was.  Afterwards the end record's
 * checksum and counts are not checked (bytes are missing), and frames
 * delta-coded against a frame that was lost are skipped, not returned, until
 * each field's chain restarts at a key frame (counted in the stats). */
int gf_reader_resync(gf_reader *r, uint64_t *from, uint64_t *to);
/* Decode a checkpoint payload: time, step and up to max items (pointers into a
 * buffer owned by the reader, valid until its next call).  *nitems gets the
 * count. */
int gf_reader_checkpoint(gf_reader *r, const void *payload, uint64_t len, double *time,
                         uint64_t *step, gf_item *items, size_t max, size_t *nitems);

/* Where the reader is or failed: file name, 0-based record index within that
 * file, byte offset of that record's start. */
void gf_reader_where(const gf_reader *r, const char **file, uint64_t *record,
                     uint64_t *offset);
/* What the last error concerns, beyond the code (e.g. the differing scene key
 * for GF_ESEQUENCE), or "" */
const char *gf_reader_detail(const gf_reader *r);

/* Counts of what has been read, and what the end record declared (0 until
 * it is seen). */
typedef struct {
    uint64_t records, frames, checkpoints;   /* read so far, all files */
    uint64_t stored_bytes[GF_NFIELDS];       /* compressed block bytes per field */
    uint64_t raw_bytes[GF_NFIELDS];          /* decoded bytes (n * 3 * 8) per field */
    int encoding[GF_NFIELDS];                /* last encoding seen, -1 if none */
    double quantum[GF_NFIELDS];
    uint64_t end_frames;                     /* from the last end record */
    int has_end;                             /* current file's end record seen */
    int has_index;
    /* after gf_reader_resync: damaged ranges skipped, their bytes, and the
     * frames skipped because they were delta-coded against a lost frame
     * (with the times of the first and last of them) */
    uint64_t resyncs, lost_bytes;
    uint64_t skipped_frames;
    double skipped_t0, skipped_t1;
} gf_reader_stats;
void gf_reader_get_stats(const gf_reader *r, gf_reader_stats *s);


/* ---- Frame names (gf_naming.c; gframe(5), FRAME NAMES) ----------------- */

/* A frame is known by the time the run asked for it: gransim writes frame k
 * at step s0 + k m, s0 = llround(transient / dt), m = llround(every / dt),
 * and names it transient + k every, while its stored time drifts from that
 * by up to k dt/2.  A derived stream states its spacing in steps with the
 * scene key every-steps (m), which then wins over every / dt.  The name of a
 * frame at step s, d = s - s0: transient + (d / m) every when m divides d,
 * else transient + d (every / m); but its stored time when that name is
 * farther from it than the rule allows (|d| |m dt - every| / m + dt, a
 * stream whose steps are not the run's), and always without dt, transient
 * and every in the scene.  Every granular tool and the Python reader select
 * frames (--from, --to) and name lags by it. */
typedef struct {
    int named;            /* 1 when the scene names frames by their steps */
    double dt;            /* integration step, s (0 when the scene has none) */
    double origin;        /* transient: the name of step origin_step, s */
    uint64_t origin_step; /* llround(transient / dt) */
    double every;         /* named interval between frames, s */
    uint64_t every_steps; /* steps between frames (m) */
    double drift;         /* |m dt - every| / m: how far names drift per step */
} gf_naming;
/* The naming of scene s: GF_OK when it names frames by steps, GF_END when
 * it does not (names are the stored times), GF_EFORMAT when every-steps is
 * not a whole number >= 1.  *nm is filled in every case (named 0 unless
 * GF_OK). */
int gf_naming_from_scene(gf_naming *nm, const gf_scene *s);
/* The name of the frame at step with stored time (see above). */
double gf_frame_name(const gf_naming *nm, uint64_t step, double time);
/* For a program that keeps every k-th frame of a stream with scene s: every
 * becomes k every and, when s names frames by steps, every-steps k m, so
 * that the derived stream states its spacing truly and names its frames as
 * the original did.  GF_OK, GF_EFORMAT (as above), GF_ENOMEM. */
int gf_naming_thin(gf_scene *s, uint64_t k);

#endif

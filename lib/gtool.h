/* gtool.h -- what every granular program shares beyond the format: the
 * parameter table, messages and exit codes, and opening inputs and outputs.
 *
 * Each program declares its parameters once, in a table of {key, default,
 * unit, help}.  From it come the GNU long options (--phi 0.2, --phi=0.2), the
 * `key = value` lines a scene file may hold, and --help; nothing else lists
 * the options, so the help cannot drift from what is accepted.
 *
 * Messages follow Unix tools: one stderr line `prog: what: why`.  Exit codes:
 * 0 success, 1 runtime or data error, 2 usage error.  Not installed: this is
 * the tools' library, not part of libgframe's API.
 */
#ifndef GTOOL_H
#define GTOOL_H

#include <stdarg.h>
#include <stdio.h>

#include "gframe.h"

#define GT_VERSION "0.1.0" /* the suite's version, shown by --version */

enum { GT_EXIT_OK = 0, GT_EXIT_DATA = 1, GT_EXIT_USAGE = 2 };

/* Parameter kinds. */
enum { GT_STR = 0, GT_NUM, GT_INT, GT_FLAG };

/* pi, for the tools' geometry (the simulator has its own, GS_PI) */
#define GT_PI 3.14159265358979323846

typedef struct {
    const char *key;   /* long option and scene-file key */
    int kind;          /* GT_STR, GT_NUM (double), GT_INT, GT_FLAG (no argument) */
    const char *def;   /* default as text, NULL for none */
    const char *unit;  /* for --help: "cm", "s", "" */
    const char *help;  /* one line */
    char shortopt;     /* 0 or a letter, e.g. 'o' */
    int flags;         /* GT_RECORDED: a parameter of the physics, written to the stream's scene */
    const char *from;  /* its default follows this other parameter (gransim's n from phi), or NULL */
} gt_param;
/* gt_param.flags */
#define GT_RECORDED 1

typedef struct {
    const char *prog;       /* name in messages */
    const char *usage;      /* synopsis after the name */
    const char *about;      /* one paragraph for --help */
    const gt_param *params; /* terminated by {NULL} */
    int scene_option;       /* accept --scene FILE of key = value lines */
} gt_tool;

/* Parsed values: one slot per table entry. */
typedef struct {
    const gt_tool *tool;
    char **value;     /* text of each parameter (default, scene file or command line) */
    int *given;       /* 2 command line, 1 scene file, 0 default */
    char **args;      /* positional arguments */
    int nargs;
} gt_opts;

/* Set the program name used in messages. */
void gt_set_prog(const char *prog);
const char *gt_prog(void);

/* Messages.  gt_die: error and exit(1); gt_usage: error, hint and exit(2). */
void gt_warn(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
_Noreturn void gt_die(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
_Noreturn void gt_usage(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* A library error on a reader: "prog: FILE: record R at byte B: message (detail)". */
_Noreturn void gt_die_reader(gf_reader *r, int rc);
/* Same text without exiting, for warnings. */
void gt_warn_reader(gf_reader *r, int rc);

/* Parse argv against the tool's table.  Handles --help and --version (print,
 * exit 0), and --scene FILE when enabled.  Exits 2 on a usage error. */
void gt_parse(gt_opts *o, const gt_tool *tool, int argc, char **argv);
void gt_opts_free(gt_opts *o);

/* Value access; the key must be in the table (a programming error otherwise).
 * Numbers are checked: trailing junk, range [lo, hi] (use -INFINITY/INFINITY
 * for open); failure exits 2 naming the option. */
const char *gt_str(const gt_opts *o, const char *key);     /* NULL if unset */
double gt_num(const gt_opts *o, const char *key, double lo, double hi);
long gt_int(const gt_opts *o, const char *key, long lo, long hi);
int gt_flag(const gt_opts *o, const char *key);
int gt_given(const gt_opts *o, const char *key);           /* 0, 1 or 2 as above */
/* Print --help text to f. */
void gt_help(const gt_tool *tool, FILE *f);

/* Strict text to number conversion: 0 on success, -1 on junk or range. */
int gt_parse_double(const char *s, double *v);
int gt_parse_long(const char *s, long *v);

/* Open an output for binary stream data: "-" or NULL is stdout, refused when
 * it is a terminal.  Files are written under a temporary name (PATH.tmp) and
 * moved into place by gt_output_commit, so a failure never leaves a
 * half-written file.  Devices and fifos (/dev/null) are written in place.
 * One policy for every tool:
 *  - an existing file is replaced only when it could be written in place:
 *    a read-only PATH (or one in a read-only place) is refused, exit 1, as
 *    gransim refuses it;
 *  - one writer per file: PATH (when it exists) and PATH.tmp are locked
 *    (gt_lock_or_die) until the commit, so a second program writing the same
 *    output stops at once, exit 1, naming the file and the process holding it.
 * Exits 1 with a message on any failure. */
typedef struct {
    int fd;
    char *path;  /* final path, NULL for stdout; kept after gt_output_abort for messages */
    char *tmp;   /* temporary path, NULL for stdout and devices */
    int binary;
    int lockfd;  /* the existing PATH, held locked until the commit, or -1 */
} gt_output;
void gt_output_open(gt_output *out, const char *path, int binary);
/* fsync (files), rename into place, close; exits 1 with a message on failure. */
void gt_output_commit(gt_output *out);
/* Remove the temporary file (after an error).  out->path stays valid (for the
 * message that follows); gt_output_name still names it. */
void gt_output_abort(gt_output *out);
/* The output's name for messages: its path, or "(stdout)". */
const char *gt_output_name(const gt_output *out);
/* After a library error rc writing the output: abort it and exit, quietly
 * with 0 when the reader of a pipe went away (GF_EPIPE), else with 1 and
 * "PROG: NAME: what[: why]". */
_Noreturn void gt_output_fail(gt_output *out, int rc);
/* A text output (a table, a dump): gt_output_open with binary 0, as a FILE.
 * gt_text_close flushes with a check and moves a file into place (exits 1 on
 * failure, after removing the temporary file). */
FILE *gt_text_open(const char *path, gt_output *out);
void gt_text_close(FILE *f, gt_output *out);
/* Close stdout with a check, so a full disk is never silent (call at exit of
 * text-writing tools). */
void gt_close_stdout(void);

/* ---- One writer per file (gt_lock.c) ----
 * Lock fd's file for this open file alone (flock LOCK_EX | LOCK_NB; the lock
 * goes with the last descriptor on it, so also with a killed process).
 * 0, or -1 with errno (EWOULDBLOCK when another holds it, *holder then its
 * process id, or 0 when the system does not say). */
int gt_lock_try(int fd, long *holder);
/* "PROG: PATH: in use: process N is writing it ..." and exit 1. */
_Noreturn void gt_lock_die(const char *path, long holder);
/* Lock fd (a regular file; devices and fifos are left alone) or exit 1 with
 * that message.  Take it before changing anything in the file. */
void gt_lock_or_die(int fd, const char *path);

/* A checkpoint file replaced by rename at every write, and its NAME.tmp,
 * held by one run: at every moment one of them exists and is locked.
 * gt_ckpt_lock at start, before writing anything (exits 1 when another run
 * holds them); gt_ckpt_open_tmp for each write (a descriptor on NAME.tmp,
 * locked and empty); after rename(NAME.tmp, NAME), gt_ckpt_placed with that
 * descriptor, which then keeps the lock (do not close it). */
typedef struct {
    char *path, *tmp;
    int fd;          /* holds the lock: the inode at path, or the placeholder at tmp */
    int placeholder; /* fd is an unused NAME.tmp made at start (removed at exit) */
} gt_ckpt;
void gt_ckpt_lock(gt_ckpt *k, const char *path);
/* Also exits 1 when the run's checkpoint was removed or replaced by another
 * program (a second copy of the job that started afresh): writing on would
 * fight it. */
int gt_ckpt_open_tmp(gt_ckpt *k);
/* Before the rename: exits 1 when NAME.tmp is no longer fd's file. */
void gt_ckpt_check(const gt_ckpt *k, int fd);
void gt_ckpt_placed(gt_ckpt *k, int fd);

/* Open a reader over argv-style inputs (none means stdin); exits 1 on error. */
gf_reader *gt_open_inputs(char **paths, int npaths);
/* A time window over a trajectory: --from and --to in seconds (the same
 * options in every tool that reads frames), and --every k (keep every k-th
 * frame) when the tool's table has it. */
#define GT_WINDOW_PARAMS                                                           \
    {"from", GT_NUM, NULL, "s", "first frame time to use (default: the first)", 0}, \
    {"to", GT_NUM, NULL, "s", "last frame time to use (default: the last)", 0}
typedef struct {
    double from, to;
    long every;
    int have_from, have_to;
    long seen;
    /* how frames are named (from the stream's scene at the first call) */
    int started, named;
    double half_step, transient, interval, drift;
    uint64_t first_step, every_steps;
    gf_naming naming;
} gt_window;
void gt_window_init(gt_window *w, const gt_opts *o);
/* Next frame in the window: GF_OK, GF_END, or a reader error.  The first call
 * seeks to --from (by the index on a seekable file).
 * A bound takes the frames it names: within half a time step (the scene's
 * dt) of it, by the time the run asked for (gransim's transient + k every,
 * from which a frame's stored time drifts by up to k dt/2, frames lying a
 * whole number of steps apart); without dt in the scene, by the stored time
 * within 1e-9 relative.
 * Damage: an error before the first frame after --to is returned (the
 * window may have lost frames); frames after that one are read on without
 * decoding, and damage in them is only warned of (two lines on stderr),
 * GF_END returned: the window's frames are whole. */
int gt_window_next(gf_reader *r, gt_window *w, gf_frame *f);

/* The fields of a frame a tool uses, checked by one rule for every tool:
 *  - each present: a frame may lack a field the one before had (gframe(5):
 *    it breaks that field's chain), but a tool needing it cannot go on;
 *  - (gt_frame_use) every value finite, and positions within
 *    +-GT_MAX_POSITION cm, beyond which an unwrapped trajectory means
 *    nothing (gransim's --init refuses the same, GS_MAX_UNWRAPPED).
 * Otherwise exit 1 naming the frame, the grain and the values:
 * "PROG: FILE: record R at byte B: frame at t = T s (step S): what".  Call
 * right after the reader gave the frame (gt_window_next), so that the record
 * named is the frame's.  gt_frame_need checks presence only (for gframe dump,
 * which prints values as they are stored), gt_frame_finite presence and
 * finite values (for gframe cat, which copies positions as they are). */
#define GT_MAX_POSITION 1e7
void gt_frame_use(gf_reader *r, const gf_frame *f, unsigned fields);
void gt_frame_finite(gf_reader *r, const gf_frame *f, unsigned fields);
void gt_frame_need(gf_reader *r, const gf_frame *f, unsigned fields);
/* Exit 1 with "PROG: FILE: record R at byte B: frame at t = T s (step S)WHAT". */
_Noreturn void gt_die_frame(gf_reader *r, const gf_frame *f, const char *what);

/* A stream holding a substrate and no frames (mksubstrate's, given where a
 * trajectory is wanted): exit 1 saying so.  Call where a tool finds no frame,
 * or misses the scene keys of grains; returns when the stream is not one. */
void gt_substrate_only(gf_reader *r, const char *name);

/* Realisations: without --ensemble every input is one trajectory (files in
 * order); with it each argument is one realisation, and an argument may name
 * a file group "a.gfr,b.gfr" read as one trajectory.  Fills *groups with
 * ngroups arrays of paths (free with gt_groups_free). */
typedef struct {
    char **paths;
    int n;
} gt_group;
gt_group *gt_groups(char **args, int nargs, int ensemble, int *ngroups);
void gt_groups_free(gt_group *g, int ngroups);

/* The '#' header of a text table: the program and version, the command line,
 * the inputs with their scene parameters and history (provenance travels with
 * the data), then a line naming the columns with their units. */
void gt_table_header(FILE *f, int argc, char **argv, const gt_group *groups, int ngroups, const gf_scene *scene,
                     const char *columns);

/* Writer options from the common --encoding / --quantum-* / --level / --key
 * parameters when the table has them. */
void gt_write_opts(const gt_opts *o, gf_write_opts *w);


/* ---- Ensembles (gt_ensemble.c) ----
 * Realisations combined into one table share every physical parameter of
 * their scenes; only the keys gt_scene_key_may_differ names may differ
 * (seed, substrate, the recorded length, storage: the list and why are in
 * gt_ensemble.c and msd(1)).  A difference is refused, exit 1, naming the
 * key and both inputs, unless --mixed (GT_MIXED_PARAM) allows it; the
 * header then says which keys differ and lists every value. */
#define GT_MIXED_PARAM \
    {"mixed", GT_FLAG, NULL, "", "allow realisations whose physical scene parameters differ (listed in the header)", 0}
typedef struct {
    int n;                  /* realisations */
    const gt_group *groups; /* their files (NULL for fitdiff's tables) */
    char **label;           /* each one's name in messages */
    gf_scene **scene;       /* each one's scene, NULL until known */
    int mixed, warned;
} gt_ensemble;
/* 1 for a scene key whose value may differ between realisations. */
int gt_scene_key_may_differ(const char *key);
/* Over n realisations (groups may be NULL: then call gt_ensemble_labels). */
void gt_ensemble_init(gt_ensemble *e, const gt_group *groups, int n, int mixed);
void gt_ensemble_labels(gt_ensemble *e, const char *const *labels);
/* Read the scene of every realisation not read from stdin and compare them
 * (before any frame is read: a refusal costs nothing).  Exits 1 on a
 * difference (without --mixed) or an unreadable input. */
void gt_ensemble_open(gt_ensemble *e);
/* Realisation k's scene, as its reader has it: kept (a copy) and compared
 * with the others known.  Call when each realisation is opened. */
void gt_ensemble_add(gt_ensemble *e, int k, const gf_scene *scene);
void gt_ensemble_free(gt_ensemble *e);
/* The '#' header of a combined table (gt_table_header's, for several
 * scenes): program, command, every input with its seed and substrate, a
 * '# mixed:' line naming the physical keys that differ, the scene lines (a
 * key that differs as "by realisation: V1, V2, ..."), every realisation's
 * history, and the columns. */
void gt_ensemble_header(FILE *f, int argc, char **argv, const gt_ensemble *e, const char *columns);


/* ---- Do the data and the scene agree? (gt_check.c) ---- */
/* Every value of s whose meaning the suite knows (L, sigma, dt, en, n ...)
 * is a number in its range; exits 1 naming the key and value otherwise. */
void gt_scene_check_values(const gf_scene *s, const char *name);
/* The first frame f against s's L and sigma: a possible packing fraction,
 * positions near the box.  fatal: exit 1 (gframe pack), else a
 * warning (the analysis tools).  0 when they agree, -1 after a warning.
 * Positions: their spread in x and y at most 4 L (gt_check.c says why). */
int gt_box_check(const char *name, const gf_scene *s, const gf_frame *f, int fatal);
/* Wrapped positions, frame by frame: positions that stay in the box while
 * a grain jumps by more than L/2 between frames are, by mode, refused
 * (exit 1 naming the grain and the frames), unwrapped in place by the
 * minimum image, or warned of once.  L <= 0: nothing checked. */
enum { GT_WRAP_REFUSE = 0, GT_WRAP_UNWRAP = 1, GT_WRAP_WARN = 2 };
typedef struct {
    double L;
    int unwrap, inside, warned; /* unwrap: the mode */
    size_t n;
    long frames;
    double prev_t;
    double *prev, *raw; /* the last frame's positions as written and as given, n x 2 */
} gt_unwrap;
void gt_unwrap_init(gt_unwrap *u, double L, int mode);
void gt_unwrap_frame(gt_unwrap *u, const char *name, gf_frame *f, long frame);
void gt_unwrap_free(gt_unwrap *u);


/* ---- LAMMPS and LIGGGHTS text dumps (gt_lammps.c) ----
 * dump custom frames one at a time, atoms sorted by id, positions unwrapped
 * where the dump allows (xu, or x with image flags) and shifted so that the
 * box starts at 0 in x and y; errors (a box not periodic and square in x
 * and y, a truncated frame, bad numbers) exit 1 naming the line. */
typedef struct {
    uint64_t step;      /* ITEM: TIMESTEP */
    double time;        /* ITEM: TIME, NAN when absent */
    uint32_t n;
    double lo[3], hi[3];
    char bounds[3][8];  /* "pp", "ff", ... */
    unsigned fields;    /* GF_FIELD_BIT of what the columns hold */
    int wrapped;        /* positions x y z without image flags */
    int has_radius;     /* radius or diameter column */
    double *pos, *vel, *omega; /* 3 n each, by grain (rank of the id) */
    double *radius;     /* n */
    long line;          /* of its ITEM: TIMESTEP */
    char *columns;      /* the names of its ATOMS line */
} gt_lammps_frame;
typedef struct gt_lammps gt_lammps;
/* 1 when a text's first line starts a LAMMPS dump. */
int gt_lammps_is_dump(const char *first_line);
/* Over in (not closed), name for messages, first_line already read (or NULL). */
gt_lammps *gt_lammps_open(FILE *in, const char *name, const char *first_line);
/* The next frame (valid until the next call): 0, or 1 at the end of the dump. */
int gt_lammps_next(gt_lammps *d, gt_lammps_frame **f);
void gt_lammps_close(gt_lammps *d);

#endif

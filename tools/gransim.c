/* gransim -- the dynamics of a vertically shaken quasi-2D granular gas over a
 * floor of fixed scatterers (doc/model.md), written as a frame stream.
 *
 * main() reads as: resolve the parameters (command line, scene file, or the
 * checkpoint being resumed), set up the state (random, from --init, or from
 * the checkpoint), open the output (new, or cut back to the checkpoint and
 * continued), run the steps writing frames and checkpoints, then summarise.
 *
 * Checkpoints make a run restartable bit for bit: they hold the full state in
 * doubles, the step (time is step * dt), the next frame's number, the RNG and
 * the byte count and CRC32 of the output written so far.  A resume verifies
 * that CRC, cuts the output back to exactly those bytes and continues; the
 * writer rebuilds its delta-coding state from the file, so the stream comes
 * out byte for byte as an uninterrupted run's.
 */
/* realpath(3) is XSI */
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <zlib.h>

#include "gframe.h"
#include "gs_law.h"
#include "gs_sim.h"
#include "gt_rng.h"
#include "gtool.h"

/* One table drives the options, --help, the man-page check, the scene file,
 * and resuming: GT_RECORDED marks the parameters of the run (written to the
 * stream's scene, restored from a checkpoint, never changed by a resume but
 * for time), `from` the option whose value a parameter's default follows
 * (--n from --phi): given, it overrides what the checkpoint recorded of the
 * other.  The rest is input and output, not part of the run. */
static const gt_param params[] = {
    {"L", GT_NUM, "16", "cm", "side of the periodic square box", 0, GT_RECORDED, NULL},
    {"n", GT_INT, NULL, "", "number of grains (default: from --phi)", 0, GT_RECORDED, "phi"},
    {"phi", GT_NUM, "0.15", "", "packing fraction N pi sigma^2 / (4 L^2)", 0, GT_RECORDED, NULL},
    {"sigma", GT_NUM, "0.44", "cm", "grain diameter", 0, GT_RECORDED, NULL},
    {"density", GT_NUM, "7.8", "g/cm^3", "grain density (steel)", 0, GT_RECORDED, NULL},
    {"gap", GT_NUM, NULL, "cm", "plate separation h (default 1.6 sigma + sigma_hs/4)", 0, GT_RECORDED, NULL},
    {"freq", GT_NUM, "60", "Hz", "drive frequency f", 0, GT_RECORDED, NULL},
    {"amplitude", GT_NUM, NULL, "cm", "drive amplitude A (default: from --gamma)", 0, GT_RECORDED, "gamma"},
    {"gamma", GT_NUM, "3.5", "", "dimensionless acceleration (2 pi f)^2 A / g", 0, GT_RECORDED, NULL},
    {"tn", GT_NUM, "7.1e-5", "s", "collision time t_n of every contact", 0, GT_RECORDED, NULL},
    {"en", GT_NUM, "0.36", "", "restitution sphere-sphere", 0, GT_RECORDED, NULL},
    {"en-scatterer", GT_NUM, NULL, "", "restitution sphere-scatterer (default: --en)", 0, GT_RECORDED, "en"},
    {"en-plate", GT_NUM, "0.878", "", "restitution sphere-plate (floor and ceiling)", 0, GT_RECORDED, NULL},
    {"restitution", GT_STR, "nominal", "", "nominal: e_n sets the damping as in the paper; real: e_n is the restitution the clamped law must produce", 0, GT_RECORDED, NULL},
    /* a shorthand for the four below, which are what the scene records */
    {"mu", GT_NUM, "0.25", "", "Coulomb friction of every surface", 0},
    {"mu-sphere", GT_NUM, NULL, "", "friction sphere-sphere (default: --mu)", 0, GT_RECORDED, "mu"},
    {"mu-scatterer", GT_NUM, NULL, "", "friction sphere-scatterer (default: --mu)", 0, GT_RECORDED, "mu"},
    {"mu-floor", GT_NUM, NULL, "", "friction sphere-floor (default: --mu)", 0, GT_RECORDED, "mu"},
    {"mu-ceiling", GT_NUM, NULL, "", "friction sphere-ceiling (default: --mu)", 0, GT_RECORDED, "mu"},
    /* rolling resistance (doc/model.md "Rolling resistance"): a shorthand for
     * the four below; the scene records them only when one is not 0, so
     * that streams without it read as before */
    {"mu-roll", GT_NUM, "0", "", "rolling resistance of every surface: a torque mu_r R_r |F_n| against the rolling spin", 0},
    {"mu-roll-sphere", GT_NUM, NULL, "", "rolling resistance sphere-sphere (default: --mu-roll)", 0, GT_RECORDED, "mu-roll"},
    {"mu-roll-scatterer", GT_NUM, NULL, "", "rolling resistance sphere-scatterer (default: --mu-roll)", 0, GT_RECORDED, "mu-roll"},
    {"mu-roll-floor", GT_NUM, NULL, "", "rolling resistance sphere-floor (default: --mu-roll)", 0, GT_RECORDED, "mu-roll"},
    {"mu-roll-ceiling", GT_NUM, NULL, "", "rolling resistance sphere-ceiling (default: --mu-roll)", 0, GT_RECORDED, "mu-roll"},
    {"friction", GT_STR, "capped", "", "capped: |F_t| <= 0.1 m_t |v_t| / dt, so sliding stops without chatter; pure: the plain Coulomb law", 0, GT_RECORDED, NULL},
    {"plate-friction", GT_STR, "contact", "", "which velocity the floor's and ceiling's friction acts on: contact (the contact point's, v - R w x n: rigid-body mechanics) or centre (the grain's centre, v: gives the paper's VDF peak, not energy-consistent)", 0, GT_RECORDED, NULL},
    {"gravity", GT_NUM, "981", "cm/s^2", "gravitational acceleration", 0, GT_RECORDED, NULL},
    {"dt", GT_NUM, NULL, "s", "time step (default t_n/100)", 0, GT_RECORDED, "tn"},
    {"transient", GT_NUM, "10", "s", "simulated time before recording starts", 0, GT_RECORDED, NULL},
    {"time", GT_NUM, "40", "s", "simulated time recorded", 0, GT_RECORDED, NULL},
    {"every", GT_NUM, "0.01", "s", "time between frames", 0, GT_RECORDED, NULL},
    {"fields", GT_STR, "pos,vel,omega", "", "fields written: pos, vel, omega", 0, GT_RECORDED, NULL},
    {"encoding", GT_STR, "quant", "", "f64, f32 or quant, or per field: pos=quant,vel=f32", 0, GT_RECORDED, NULL},
    {"quantum-pos", GT_NUM, GF_XSTR(GF_QUANTUM_POS), "cm", "position step of the quant encoding", 0, GT_RECORDED, NULL},
    {"quantum-vel", GT_NUM, GF_XSTR(GF_QUANTUM_VEL), "cm/s", "velocity step of the quant encoding", 0, GT_RECORDED, NULL},
    {"quantum-omega", GT_NUM, GF_XSTR(GF_QUANTUM_OMEGA), "rad/s", "angular velocity step of the quant encoding", 0, GT_RECORDED, NULL},
    {"key-interval", GT_INT, "100", "frames", "a key frame (no delta coding) every this many", 0, GT_RECORDED, NULL},
    {"level", GT_INT, "6", "", "deflate level, 1 (fast) to 9 (small)", 0, GT_RECORDED, NULL},
    {"seed", GT_INT, "1", "", "seed of the initial conditions", 0, GT_RECORDED, NULL},
    {"substrate", GT_STR, NULL, "", "substrate stream from mksubstrate (default: a flat floor)", 0, GT_RECORDED, NULL},
    {"init", GT_STR, NULL, "", "initial state: the first frame of this stream (default: random)", 0, GT_RECORDED, NULL},
    {"max-overlap", GT_NUM, "0.05", "sigma", "stop when an overlap exceeds this fraction of sigma", 0, GT_RECORDED, NULL},
    {"output", GT_STR, "-", "", "output stream file", 'o'},
    {"checkpoint", GT_STR, NULL, "", "checkpoint file, written atomically", 0},
    {"checkpoint-every", GT_NUM, "0", "s", "simulated time between checkpoints (0: only on SIGINT/SIGTERM)", 0},
    {"resume", GT_STR, NULL, "", "continue the run saved in this checkpoint", 0},
    {"quiet", GT_FLAG, NULL, "", "no start-up report, progress line or summary", 'q'},
    {"progress-every", GT_NUM, "60", "s", "wall-clock seconds between progress lines when stderr is not a terminal (0: none)", 0},
    {"integrator", GT_STR, "jump", "", "jump: grains provably in free flight advanced in closed form (equal to plain up to rounding); skip: their contact search skipped, each step still taken (the same bits as plain); plain: every grain searched every step", 0, GT_RECORDED, NULL},
    {NULL}};

static const gt_tool tool = {"gransim", "[OPTION...] [-o OUT]",
                             "Simulate the shaken quasi-2D granular gas of the paper and write a frame stream "
                             "(gframe(5)). Defaults are the paper's values, but for its rough floor: give --substrate (mksubstrate).",
                             params, 1};

static volatile sig_atomic_t stop_signal;
static const gf_scene *resume_scene; /* the checkpoint's, when resuming */
static void on_signal(int sig) { stop_signal = sig; }

typedef struct {
    gs_sim sim;
    gf_scene *scene;          /* the run's parameters */
    gf_write_opts wo;
    unsigned fields;
    double transient, time, every, ckpt_every;
    uint64_t step_end, ckpt_steps, frame_k, nframes;
    uint64_t first_step, every_steps; /* frame k is at step first_step + k every_steps */
    uint64_t seed;
    gt_rng rng;
    int quiet;
    double progress_every;    /* wall s between log lines when stderr is no terminal */
    const char *output, *checkpoint;
    char *output_abs;         /* the output's absolute path, for the checkpoint */
    char *output_rel;         /* ... and its path from the checkpoint's folder, when inside it */
    int new_file;             /* a resumed run continuing into a new file */
    gf_writer *w;
    int out_fd;
    gt_ckpt ckl;              /* one writer per checkpoint: its lock */
    gt_output out;            /* stdout case */
    double wall0;
    uint64_t step0;
    gs_counters c0;           /* the counters when this invocation began (a resume restores them) */
} run;

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A library error as text, with the system's reason when there is one. */
static const char *why(int rc)
{
    static char buf[256];
    snprintf(buf, sizeof buf, "%s%s%s", gf_strerror(rc), rc == GF_ESYS ? ": " : "", rc == GF_ESYS ? strerror(errno) : "");
    return buf;
}

/* Why a file does not hold what a checkpoint vouches for (gf_writer_resume):
 * records that do not end at its byte count are another stream's, or one
 * changed, not "malformed". */
static const char *vouch_why(int rc)
{
    return rc == GF_EFORMAT ? "its records do not end there: another stream, or one changed"
           : rc == GF_ECRC  ? "those bytes have another CRC32: another stream, or one changed"
                            : why(rc);
}

static const char *const type_name[GS_NTYPES] = {"sphere-sphere", "sphere-scatterer", "sphere-floor", "sphere-ceiling"};

/* ---- parameters -------------------------------------------------------- */

static double opt_or(const gt_opts *o, const char *key, double fallback, double lo, double hi)
{
    return gt_str(o, key) ? gt_num(o, key, lo, hi) : fallback;
}

/* A restitution coefficient, in (0, 1]: e_n = 0 has no finite spring
 * constant (ln e_n); the fallback when the option is not given and has no
 * default of its own. */
static double restitution(const gt_opts *o, const char *key, double fallback)
{
    if (!gt_str(o, key)) return fallback;
    double e = gt_num(o, key, -INFINITY, INFINITY);
    if (!(e > 0 && e <= 1)) gt_usage("option '--%s': %s is out of range (0, 1]", key, gt_str(o, key));
    return e;
}

static void put_num(run *r, const char *key, double v)
{
    if (gf_scene_set_double(r->scene, key, v)) gt_die("out of memory");
}

static void put_str(run *r, const char *key, const char *v)
{
    if (gf_scene_set(r->scene, key, v)) gt_die("scene value for '%s' is not one line", key);
}

/* Read the substrate stream into the state; checks its L against ours. */
static void load_substrate(run *r, const char *path, double L, double *sigma_hs)
{
    gf_reader *rd = NULL;
    const char *paths[] = {path};
    int rc = gf_reader_open(&rd, paths, 1);
    if (rc) gt_die_reader(rd, rc);
    const gf_scene *s = gf_reader_scene(rd);
    double sl;
    if (gf_scene_get_double(s, "L", &sl) == GF_OK && fabs(sl - L) > 1e-12 * L)
        gt_die("%s: the substrate is for L = %g, the run has L = %g", path, sl, L);
    double d;
    if (gf_scene_get_double(s, "scatterer-diameter", &d) == GF_OK) *sigma_hs = d;
    const double *xy;
    uint32_t ns = gf_reader_substrate(rd, &xy);
    if (!ns) gt_die("%s: the stream holds no substrate", path);
    r->sim.s.nsub = ns;
    r->sim.s.sub = malloc(2 * (size_t)ns * sizeof(double));
    if (!r->sim.s.sub) gt_die("out of memory");
    memcpy(r->sim.s.sub, xy, 2 * (size_t)ns * sizeof(double));
    gf_frame f;
    while ((rc = gf_reader_next_frame(rd, &f)) == GF_OK) {}
    if (rc != GF_END) gt_die_reader(rd, rc); /* a damaged substrate file is refused */
    const char *seed = gf_scene_get(s, "seed");
    if (seed) put_str(r, "substrate-seed", seed);
    gf_reader_close(rd);
}

static long init_grains(const char *path);

/* Everything from the options into the model and the scene; exits 2 on an
 * impossible request. */
static void resolve(run *r, const gt_opts *o)
{
    gs_model *m = &r->sim.m;
    memset(m, 0, sizeof *m);
    m->L = gt_num(o, "L", 1e-6, 1e6);
    m->sigma = gt_num(o, "sigma", 1e-6, 1e3);
    if (m->sigma >= m->L / 2) gt_usage("--sigma %g must be less than half of --L %g", m->sigma, m->L);
    m->density = gt_num(o, "density", 1e-9, 1e9);
    m->freq = gt_num(o, "freq", 0, 1e9);
    m->gravity = gt_num(o, "gravity", 0, 1e9);
    m->tn = gt_num(o, "tn", 1e-12, 1e3);
    m->dt = opt_or(o, "dt", m->tn / GS_PAPER_DT_PER_TN, 1e-15, 1e3);
    m->sigma_hs = GS_PAPER_SIGMA_HS;
    r->scene = gf_scene_new();
    if (!r->scene) gt_die("out of memory");
    if (gt_str(o, "substrate")) load_substrate(r, gt_str(o, "substrate"), m->L, &m->sigma_hs);
    if (resume_scene) gf_scene_get_double(resume_scene, "scatterer-diameter", &m->sigma_hs);
    m->gap = opt_or(o, "gap", 1.6 * m->sigma + m->sigma_hs / 4, 1e-9, 1e6);
    if (m->gap <= m->sigma) gt_usage("--gap %g leaves no room for grains of diameter %g", m->gap, m->sigma);
    double w = 2 * GS_PI * m->freq;
    if (gt_str(o, "amplitude")) {
        m->amplitude = gt_num(o, "amplitude", 0, 1e6);
    } else {
        double G = gt_num(o, "gamma", 0, 1e6);
        m->amplitude = w > 0 ? G * m->gravity / (w * w) : 0;
    }
    double Gamma = m->gravity > 0 ? w * w * m->amplitude / m->gravity : 0;
    double en = restitution(o, "en", NAN), enh = restitution(o, "en-scatterer", en), enp = restitution(o, "en-plate", NAN);
    const char *rest = gt_str(o, "restitution");
    int real = !strcmp(rest, "real");
    if (!real && strcmp(rest, "nominal")) gt_usage("--restitution: 'nominal' or 'real', not '%s'", rest);
    double asked[GS_NTYPES] = {en, enh, enp, enp};
    for (int k = 0; k < GS_NTYPES; k++) {
        m->en[k] = asked[k];
        if (real) {
            m->en[k] = gs_nominal_for_real(m->tn, asked[k]);
            if (m->en[k] < 0) {
                double emin;
                gs_clamped_restitution(m->tn, 1e-12, &emin, NULL);
                gt_usage("%s: a restitution of %g cannot be produced by the clamped law (it gives at least %.3f)",
                         type_name[k], asked[k], emin);
            }
        }
    }
    double mu = gt_num(o, "mu", 0, 100);
    m->mu[GS_SPHERE] = opt_or(o, "mu-sphere", mu, 0, 100);
    m->mu[GS_SCATTERER] = opt_or(o, "mu-scatterer", mu, 0, 100);
    m->mu[GS_FLOOR] = opt_or(o, "mu-floor", mu, 0, 100);
    m->mu[GS_CEILING] = opt_or(o, "mu-ceiling", mu, 0, 100);
    double mur = gt_num(o, "mu-roll", 0, 100);
    m->mu_roll[GS_SPHERE] = opt_or(o, "mu-roll-sphere", mur, 0, 100);
    m->mu_roll[GS_SCATTERER] = opt_or(o, "mu-roll-scatterer", mur, 0, 100);
    m->mu_roll[GS_FLOOR] = opt_or(o, "mu-roll-floor", mur, 0, 100);
    m->mu_roll[GS_CEILING] = opt_or(o, "mu-roll-ceiling", mur, 0, 100);
    const char *fr = gt_str(o, "friction");
    if (!strcmp(fr, "capped")) m->friction = GS_FRICTION_CAPPED;
    else if (!strcmp(fr, "pure")) m->friction = GS_FRICTION_PURE;
    else gt_usage("--friction: 'capped' or 'pure', not '%s'", fr);
    const char *pf = gt_str(o, "plate-friction");
    if (!strcmp(pf, "contact")) m->plate_friction = GS_PLATE_CONTACT;
    else if (!strcmp(pf, "centre") || !strcmp(pf, "center")) m->plate_friction = GS_PLATE_CENTRE, pf = "centre";
    else gt_usage("--plate-friction: 'contact' or 'centre', not '%s'", pf);
    gs_model_derive(m);

    /* grains */
    double cover = GS_PI * m->sigma * m->sigma / (4 * m->L * m->L);
    long n;
    if (gt_str(o, "n")) {
        n = gt_int(o, "n", 0, (long)GF_MAX_PARTICLES);
    } else if (gt_str(o, "init") && !gt_given(o, "phi")) {
        n = init_grains(gt_str(o, "init")); /* as many as the initial state holds */
    } else {
        double phi = gt_num(o, "phi", 0, 1);
        n = lround(phi / cover);
    }
    r->sim.s.n = (uint32_t)n;
    if ((double)n * cover > 0.9069) /* hexagonal close packing of disks */
        gt_usage("%ld grains cannot lie flat in the box (packing fraction %.3f > 0.9069)", n, (double)n * cover);

    /* the step must be stable for every contact type the scene has */
    for (int k = 0; k < GS_NTYPES; k++) {
        if (k == GS_SCATTERER && !r->sim.s.nsub) continue;
        double lim = gs_dt_limit(m, k);
        if (m->dt >= lim)
            gt_usage("--dt %.9g is beyond the stability limit %.9g s of %s contacts (t_n = %g s; use dt <= t_n/10)",
                     m->dt, lim, type_name[k], m->tn);
    }
    r->transient = gt_num(o, "transient", 0, 1e9);
    r->time = gt_num(o, "time", 0, 1e9);
    r->every = gt_num(o, "every", 0, 1e9);
    /* a relative slack of 1e-9: --every 7.1e-7 is the default dt = t_n/100 = 7.100000000000001e-7 */
    if (!(r->every >= m->dt * (1 - 1e-9)))
        gt_usage("--every %.9g must be at least one time step (%.9g s)", r->every, m->dt);
    r->nframes = (uint64_t)floor(r->time / r->every * (1 + 1e-12)) + 1;
    double total = (r->transient + r->time) / m->dt;
    if (total > 9e18) gt_usage("the run needs more than 2^63 steps");
    /* Frames lie a whole number of steps apart, so they are exactly equally
     * spaced in time (msd needs that); the interval is the nearest one. */
    r->first_step = (uint64_t)llround(r->transient / m->dt);
    r->every_steps = (uint64_t)llround(r->every / m->dt);
    r->step_end = r->first_step + (r->nframes - 1) * r->every_steps;
    r->ckpt_every = gt_num(o, "checkpoint-every", 0, 1e9);
    r->ckpt_steps = r->ckpt_every > 0 ? (uint64_t)fmax(1, llround(r->ckpt_every / m->dt)) : 0;
    if (gf_fields_from_list(gt_str(o, "fields"), &r->fields) || !r->fields)
        gt_usage("--fields: a comma-separated list of pos, vel, omega");
    gt_write_opts(o, &r->wo);
    r->seed = (uint64_t)gt_int(o, "seed", 0, 0x7fffffffffffffffL);
    r->sim.max_overlap_frac = gt_num(o, "max-overlap", 1e-9, 1);

    /* the scene: every parameter that shaped the stream, resolved */
    put_num(r, "L", m->L);
    put_num(r, "n", (double)n);
    put_num(r, "phi", (double)n * cover);
    put_num(r, "sigma", m->sigma);
    put_num(r, "density", m->density);
    put_num(r, "gap", m->gap);
    put_num(r, "freq", m->freq);
    put_num(r, "amplitude", m->amplitude);
    put_num(r, "gamma", Gamma);
    put_num(r, "tn", m->tn);
    put_num(r, "en", asked[GS_SPHERE]);
    put_num(r, "en-scatterer", asked[GS_SCATTERER]);
    put_num(r, "en-plate", asked[GS_FLOOR]);
    put_str(r, "restitution", rest);
    put_num(r, "mu-sphere", m->mu[GS_SPHERE]);
    put_num(r, "mu-scatterer", m->mu[GS_SCATTERER]);
    put_num(r, "mu-floor", m->mu[GS_FLOOR]);
    put_num(r, "mu-ceiling", m->mu[GS_CEILING]);
    if (m->mu_roll[GS_SPHERE] > 0 || m->mu_roll[GS_SCATTERER] > 0 || m->mu_roll[GS_FLOOR] > 0 ||
        m->mu_roll[GS_CEILING] > 0) {
        put_num(r, "mu-roll-sphere", m->mu_roll[GS_SPHERE]);
        put_num(r, "mu-roll-scatterer", m->mu_roll[GS_SCATTERER]);
        put_num(r, "mu-roll-floor", m->mu_roll[GS_FLOOR]);
        put_num(r, "mu-roll-ceiling", m->mu_roll[GS_CEILING]);
    }
    put_str(r, "friction", fr);
    put_str(r, "plate-friction", pf);
    /* jump rounds differently from plain and skip (which give the same bits):
     * a resumed run must go on with the same integrator */
    const char *integ = gt_str(o, "integrator");
    if (strcmp(integ, "jump") && strcmp(integ, "skip") && strcmp(integ, "plain"))
        gt_usage("--integrator: 'jump', 'skip' or 'plain', not '%s'", integ);
    r->sim.integrator = !strcmp(integ, "jump") ? GS_JUMP : !strcmp(integ, "skip") ? GS_SKIP : GS_PLAIN;
    put_str(r, "integrator", integ);
    put_num(r, "gravity", m->gravity);
    put_num(r, "dt", m->dt);
    put_num(r, "transient", r->transient);
    put_num(r, "time", r->time);
    put_num(r, "every", r->every);
    put_str(r, "fields", gt_str(o, "fields"));
    /* how the stream is encoded: a resumed run must write the same bytes */
    put_str(r, "encoding", gt_str(o, "encoding"));
    put_num(r, "quantum-pos", r->wo.quantum[GF_POS]);
    put_num(r, "quantum-vel", r->wo.quantum[GF_VEL]);
    put_num(r, "quantum-omega", r->wo.quantum[GF_OMEGA]);
    put_num(r, "key-interval", r->wo.key_interval);
    put_num(r, "level", r->wo.level);
    put_num(r, "seed", (double)r->seed);
    put_str(r, "rng", GT_RNG_NAME);
    put_num(r, "max-overlap", r->sim.max_overlap_frac);
    put_num(r, "scatterer-diameter", m->sigma_hs);
    put_num(r, "n-scatterers", r->sim.s.nsub);
    if (gt_str(o, "substrate")) put_str(r, "substrate", gt_str(o, "substrate"));
    if (gt_str(o, "init")) put_str(r, "init", gt_str(o, "init"));
    for (int k = 0; k < GS_NTYPES; k++) {
        double e, tc;
        gs_clamped_restitution(m->tn, m->en[k], &e, &tc);
        char key[64];
        snprintf(key, sizeof key, "restitution-real-%s", type_name[k] + 7);
        put_num(r, key, e);
    }
    /* the table says what the scene holds: a parameter of the run left out
     * above would escape the resume's comparison */
    for (const gt_param *p = params; p->key; p++)
        if ((p->flags & GT_RECORDED) && gt_str(o, p->key) && !gf_scene_get(r->scene, p->key) &&
            !(!strncmp(p->key, "mu-roll-", 8) && gt_num(o, p->key, 0, 100) == 0)) /* no rolling resistance */
            gt_die("internal error: the run's parameter %s is not recorded in the scene", p->key);
}

/* ---- initial state ----------------------------------------------------- */

static void alloc_state(gs_state *s)
{
    s->b = calloc((size_t)s->n + 1, sizeof *s->b);
    s->w = calloc((size_t)s->n + 1, sizeof *s->w);
    if (!s->b || !s->w) gt_die("out of memory");
}

/* Random sequential placement between the plates, clear of the scatterers:
 * centres at heights where no scatterer reaches, no two grains closer than
 * sigma.  Velocities Gaussian with the plates' speed amplitude A w, no spin. */
static void place_random(run *r)
{
    gs_state *s = &r->sim.s;
    const gs_model *m = &r->sim.m;
    double zlo = (s->nsub ? m->rc_scat : m->radius) + 1e-3 * m->sigma;
    double zhi = m->gap - m->radius - 1e-3 * m->sigma;
    int low = zhi < zlo;
    if (low) zlo = zhi = m->gap / 2;
    /* a coarse grid of sigma-wide cells makes each check O(1) */
    int nc = (int)floor(m->L / m->sigma);
    if (nc < 1) nc = 1;
    double cell = m->L / nc;
    /* with fewer than 3 cells a side the 3 x 3 neighbourhood would visit
     * some cells twice and miss others: visit every cell instead */
    int span = nc < 3 ? nc : 3, off = nc < 3 ? 0 : 1;
    uint32_t *head = malloc((size_t)nc * nc * sizeof(uint32_t)), *next = malloc(((size_t)s->n + 1) * sizeof(uint32_t));
    if (!head || !next) gt_die("out of memory");
    for (size_t c = 0; c < (size_t)nc * nc; c++) head[c] = UINT32_MAX;
    /* A gap too small for grains to pass over the scatterers puts them half
     * way up, where they must also keep clear of every scatterer: a grid of
     * the scatterers, cells at least the horizontal reach wide. */
    double reach2 = m->rc_scat * m->rc_scat - zlo * zlo;
    int check_sub = low && s->nsub && reach2 > 0;
    int ns = check_sub ? (int)floor(m->L / sqrt(reach2)) : 1;
    if (ns < 1) ns = 1;
    if (ns > 4096) ns = 4096;
    double scell = m->L / ns;
    int sspan = ns < 3 ? ns : 3, soff = ns < 3 ? 0 : 1;
    uint32_t *shead = NULL, *snext = NULL;
    if (check_sub) {
        shead = malloc((size_t)ns * ns * sizeof(uint32_t));
        snext = malloc((size_t)s->nsub * sizeof(uint32_t));
        if (!shead || !snext) gt_die("out of memory");
        for (size_t c = 0; c < (size_t)ns * ns; c++) shead[c] = UINT32_MAX;
        for (uint32_t k = 0; k < s->nsub; k++) {
            double sx = s->sub[2 * k] - m->L * floor(s->sub[2 * k] / m->L);
            double sy = s->sub[2 * k + 1] - m->L * floor(s->sub[2 * k + 1] / m->L);
            int c = ((int)(sy / scell) % ns) * ns + (int)(sx / scell) % ns;
            snext[k] = shead[c];
            shead[c] = k;
        }
    }
    double v0 = m->amplitude * m->w;
    for (uint32_t i = 0; i < s->n; i++) {
        int placed = 0;
        for (long attempt = 0; attempt < 100000 && !placed; attempt++) {
            double x = gt_rng_uniform(&r->rng) * m->L, y = gt_rng_uniform(&r->rng) * m->L;
            double z = zlo + gt_rng_uniform(&r->rng) * (zhi - zlo);
            int cx = (int)(x / cell) % nc, cy = (int)(y / cell) % nc, clash = 0;
            for (int dy = 0; dy < span && !clash; dy++)
                for (int dx = 0; dx < span && !clash; dx++) {
                    int gx = nc < 3 ? dx : (cx + dx - off + nc) % nc, gy = nc < 3 ? dy : (cy + dy - off + nc) % nc;
                    for (uint32_t j = head[gy * nc + gx]; j != UINT32_MAX && !clash; j = next[j]) {
                        double ddx = x - s->b[j].pos[0], ddy = y - s->b[j].pos[1], ddz = z - s->b[j].pos[2];
                        ddx -= m->L * nearbyint(ddx / m->L);
                        ddy -= m->L * nearbyint(ddy / m->L);
                        if (ddx * ddx + ddy * ddy + ddz * ddz < m->sigma * m->sigma) clash = 1;
                    }
                }
            if (check_sub) {
                int sx = (int)(x / scell) % ns, sy = (int)(y / scell) % ns;
                for (int dy = 0; dy < sspan && !clash; dy++)
                    for (int dx = 0; dx < sspan && !clash; dx++) {
                        int gx = ns < 3 ? dx : (sx + dx - soff + ns) % ns, gy = ns < 3 ? dy : (sy + dy - soff + ns) % ns;
                        for (uint32_t k = shead[gy * ns + gx]; k != UINT32_MAX && !clash; k = snext[k]) {
                            double ddx = x - s->sub[2 * k], ddy = y - s->sub[2 * k + 1];
                            ddx -= m->L * nearbyint(ddx / m->L);
                            ddy -= m->L * nearbyint(ddy / m->L);
                            if (ddx * ddx + ddy * ddy < reach2) clash = 1;
                        }
                    }
            }
            if (clash) continue;
            s->b[i].pos[0] = x, s->b[i].pos[1] = y, s->b[i].pos[2] = z;
            next[i] = head[cy * nc + cx];
            head[cy * nc + cx] = i;
            placed = 1;
        }
        if (!placed)
            gt_die("cannot place %u grains between the plates without overlap (placed %u): lower --phi or --n", s->n, i);
        for (int c = 0; c < 3; c++) s->b[i].vel[c] = v0 * gt_rng_normal(&r->rng);
    }
    free(head);
    free(next);
    free(shead);
    free(snext);
}

/* The number of grains in the first frame of an --init stream (exits on a
 * stream that cannot give one). */
static long init_grains(const char *path)
{
    gf_reader *rd = NULL;
    const char *paths[] = {path};
    int rc = gf_reader_open(&rd, paths, 1);
    if (rc) gt_die_reader(rd, rc);
    gf_reader_want(rd, 0);
    gf_frame f;
    rc = gf_reader_next_frame(rd, &f);
    if (rc == GF_END) gt_die("%s: the stream holds no frame to start from", path);
    if (rc) gt_die_reader(rd, rc);
    long n = f.n;
    gf_reader_close(rd);
    return n;
}

/* Overlaps in the first step beyond this fraction of sigma are not a
 * resting contact (at the paper's stiffness a grain at rest on three
 * scatterers overlaps them by about 1e-4 sigma) but grains placed into each
 * other: their stored elastic energy is released in the first contact time. */
#define INIT_OVERLAP_WARN 0.01

static void initial_overlaps(const run *r, const char *path)
{
    const gs_model *m = &r->sim.m;
    for (int k = 0; k < GS_NTYPES; k++) {
        double xi = r->sim.c.max_overlap[k] / m->sigma;
        if (xi > INIT_OVERLAP_WARN)
            gt_warn("warning: %s: the initial state overlaps (%s) by %.3g sigma: the grains start with elastic "
                    "energy, released at once (a run stops past --max-overlap %g)",
                    path, type_name[k], xi, r->sim.max_overlap_frac);
    }
}

static void load_init(run *r, const char *path)
{
    gf_reader *rd = NULL;
    const char *paths[] = {path};
    int rc = gf_reader_open(&rd, paths, 1);
    if (rc) gt_die_reader(rd, rc);
    gf_frame f;
    rc = gf_reader_next_frame(rd, &f);
    if (rc == GF_END) gt_die("%s: the stream holds no frame to start from", path);
    if (rc) gt_die_reader(rd, rc);
    gs_state *s = &r->sim.s;
    if (f.n != s->n) gt_die("%s: holds %u grains, the run asks for %u (give --n %u)", path, f.n, s->n, f.n);
    /* the state belongs to a box and grains of a size: a stream that says
     * another would be wrapped or overlap in this one */
    const gf_scene *sc = gf_reader_scene(rd);
    double v;
    if (gf_scene_get_double(sc, "L", &v) == GF_OK && fabs(v - r->sim.m.L) > 1e-12 * r->sim.m.L)
        gt_die("%s: the state is for L = %g cm, the run has L = %g (give --L %g)", path, v, r->sim.m.L, v);
    if (gf_scene_get_double(sc, "sigma", &v) == GF_OK && fabs(v - r->sim.m.sigma) > 1e-12 * r->sim.m.sigma)
        gt_die("%s: the state is of grains of sigma = %g cm, the run has sigma = %g (give --sigma %g)", path, v,
               r->sim.m.sigma, v);
    if (!(f.fields & GF_FIELD_BIT(GF_POS))) gt_die("%s: the first frame has no positions", path);
    for (uint32_t i = 0; i < f.n; i++) {
        memcpy(s->b[i].pos, &f.data[GF_POS][3 * (size_t)i], sizeof s->b[i].pos);
        if (f.fields & GF_FIELD_BIT(GF_VEL)) memcpy(s->b[i].vel, &f.data[GF_VEL][3 * (size_t)i], sizeof s->b[i].vel);
        if (f.fields & GF_FIELD_BIT(GF_OMEGA))
            memcpy(s->w[i].omega, &f.data[GF_OMEGA][3 * (size_t)i], sizeof s->w[i].omega);
        for (int c = 0; c < 3; c++)
            if (!isfinite(s->b[i].pos[c]) || !isfinite(s->b[i].vel[c]) || !isfinite(s->w[i].omega[c]))
                gt_die("%s: grain %u has a value that is not a finite number", path, i);
    }
    const gs_model *md = &r->sim.m;
    for (uint32_t i = 0; i < f.n; i++) {
        double z = s->b[i].pos[2];
        if (z < 0 || z > md->gap)
            gt_die("%s: grain %u is at z = %g, outside the plates [0, %g]", path, i, z, md->gap);
        /* unwrapped coordinates this far out would round a slow grain's
         * step away (gs_model.h) */
        for (int c = 0; c < 2; c++)
            if (fabs(s->b[i].pos[c]) > GS_MAX_UNWRAPPED)
                gt_die("%s: grain %u is at %c = %g cm, beyond +-%g cm, where a step's motion is lost to rounding: "
                       "wrap the positions into the box", path, i, "xy"[c], s->b[i].pos[c], GS_MAX_UNWRAPPED);
    }
    /* only the first frame is used, but a damaged stream is refused, as a
     * damaged substrate is: read on to the end without decoding */
    gf_reader_want(rd, 0);
    while ((rc = gf_reader_next_frame(rd, &f)) == GF_OK) {}
    if (rc != GF_END) gt_die_reader(rd, rc);
    gf_reader_close(rd);
}

/* ---- checkpoints ------------------------------------------------------- */

/* The "meta" item: the integers a resumed run needs, little-endian u64. */
enum { M_STEP, M_FRAME, M_BYTES, M_CRC, M_RNG0, M_RNG1, M_RNG2, M_RNG3, M_COUNTERS,
       M_COUNT = M_COUNTERS + GS_COUNTER_WORDS };

/* Returns GF_EPIPE when the reader of standard output has gone away (the
 * checkpoint is still written: the run can go on into a file with -o), else
 * GF_OK; any other failure exits. */
static int write_checkpoint(run *r)
{
    if (!r->checkpoint) return GF_OK;
    gs_state *s = &r->sim.s;
    uint64_t bytes = 0;
    uint32_t crc = 0;
    int flushed = gf_writer_flush(r->w), rc;
    if (flushed && flushed != GF_EPIPE) gt_die("%s: %s", r->output, why(flushed));
    /* the output bytes the checkpoint vouches for must be on disk first */
    if (r->out_fd != 1 && fsync(r->out_fd) && errno != EINVAL) gt_die("%s: %s", r->output, strerror(errno));
    gf_writer_position(r->w, &bytes, &crc);
    size_t state_len = gs_state_bytes(s->n);
    unsigned char *state = malloc(state_len + 1);
    if (!state) gt_die("out of memory");
    gs_state_pack(s, state);
    uint64_t meta[M_COUNT] = {0};
    meta[M_STEP] = s->step;
    meta[M_FRAME] = r->frame_k;
    meta[M_BYTES] = bytes;
    meta[M_CRC] = crc;
    for (int k = 0; k < 4; k++) meta[M_RNG0 + k] = r->rng.s[k];
    gs_counters_pack(&r->sim.c, &meta[M_COUNTERS]);
    unsigned char metab[M_COUNT * 8];
    gs_le_put_u64(metab, meta, M_COUNT);
    const char *outname = r->out_fd == 1 ? "-" : r->output_abs ? r->output_abs : r->output;
    /* the cadence, so that a resumed run goes on checkpointing as often */
    unsigned char everyb[8];
    gs_le_put_double(everyb, &r->ckpt_every, 1);
    unsigned char *flight = NULL;
    size_t flight_len = 0;
    if ((flight_len = gs_flight_bytes(&r->sim))) {
        flight = malloc(flight_len);
        if (!flight) gt_die("out of memory");
        gs_flight_pack(&r->sim, flight);
    }
    /* the output by its absolute path and, when it lies in the checkpoint's
     * folder, by its path from there: a folder copied or moved whole
     * resumes into its own output, not the original's */
    gf_item items[6] = {{"state", state, state_len},
                        {"meta", metab, sizeof metab},
                        {"output", outname, strlen(outname)},
                        {"checkpoint-every", everyb, sizeof everyb}};
    size_t nitems = 4;
    if (r->out_fd != 1 && r->output_rel) items[nitems++] = (gf_item){"output-rel", r->output_rel, strlen(r->output_rel)};
    if (r->sim.integrator == GS_JUMP) items[nitems++] = (gf_item){"flight", flight, flight_len};

    size_t len = strlen(r->checkpoint) + 16;
    char *tmp = malloc(len), *prev = malloc(len);
    if (!tmp || !prev) gt_die("out of memory");
    snprintf(tmp, len, "%s.tmp", r->checkpoint);
    snprintf(prev, len, "%s.prev", r->checkpoint);
    int fd = gt_ckpt_open_tmp(&r->ckl); /* locked: no second run writes it */
    gf_write_opts co;
    gf_write_opts_default(&co);
    co.write_index = 0;
    co.level = 1;
    gf_writer *cw;
    rc = gf_writer_open(&cw, fd, tmp, r->scene, &co);
    if (!rc && s->nsub) rc = gf_writer_put_substrate(cw, s->nsub, s->sub);
    if (!rc) rc = gf_writer_put_checkpoint(cw, (double)s->step * r->sim.m.dt, s->step, items, nitems);
    if (!rc) rc = gf_writer_close(cw);
    else gf_writer_abandon(cw);
    if (rc) gt_die("cannot write checkpoint %s: %s", tmp, why(rc));
    if (fsync(fd)) gt_die("cannot write checkpoint %s: %s", tmp, strerror(errno));
    /* keep the previous checkpoint until the new one is in place */
    unlink(prev);
    if (link(r->checkpoint, prev) && errno != ENOENT) gt_warn("cannot keep %s: %s", prev, strerror(errno));
    gt_ckpt_check(&r->ckl, fd);
    if (rename(tmp, r->checkpoint)) gt_die("cannot move checkpoint into place as %s: %s", r->checkpoint, strerror(errno));
    gt_ckpt_placed(&r->ckl, fd); /* fd keeps the checkpoint locked while the run lives */
    free(tmp);
    free(prev);
    free(state);
    free(flight);
    return flushed;
}

/* Read a checkpoint: its scene becomes the run's parameters (options the
 * command line did not give), its items the state restored later. */
typedef struct {
    unsigned char *state;
    size_t state_len;
    unsigned char *flight; /* the jump integrator's item */
    size_t flight_len;
    uint64_t meta[M_COUNT];
    char *output;
    gf_scene *scene;
    double *sub;
    uint32_t nsub;
    double every;     /* --checkpoint-every of the run that wrote it */
    int have_every;
} checkpoint;

/* The absolute path of the folder that holds file `path` (which need not
 * exist), or NULL. */
static char *dirname_abs(const char *path)
{
    char *d = strdup(path), *slash = d ? strrchr(d, '/') : NULL;
    if (!d) return NULL;
    if (slash == d) slash[1] = 0; /* /file: the root */
    else if (slash) *slash = 0;
    char *abs = realpath(slash ? d : ".", NULL);
    free(d);
    return abs;
}

/* The path of `rel` from the folder of file `path` (NULL out of memory or
 * when that folder is gone). */
static char *beside(const char *path, const char *rel)
{
    char *dir = dirname_abs(path);
    if (!dir) return NULL;
    size_t len = strlen(dir) + strlen(rel) + 2;
    char *p = malloc(len);
    if (p) snprintf(p, len, "%s/%s", dir, rel);
    free(dir);
    return p;
}

static void read_checkpoint(const char *path, checkpoint *ck)
{
    char *rel = NULL;
    memset(ck, 0, sizeof *ck);
    struct stat st;
    if (stat(path, &st))
        gt_die("cannot resume from checkpoint %s: %s%s", path, strerror(errno),
               errno == ENOENT ? " (if the run never wrote one, start it again)" : "");
    gf_reader *rd = NULL;
    const char *paths[] = {path};
    int rc = gf_reader_open(&rd, paths, 1);
    if (rc) gt_die_reader(rd, rc);
    ck->scene = gf_scene_dup(gf_reader_scene(rd));
    const double *xy;
    ck->nsub = gf_reader_substrate(rd, &xy);
    if (ck->nsub) {
        ck->sub = malloc(2 * (size_t)ck->nsub * sizeof(double));
        if (!ck->sub) gt_die("out of memory");
        memcpy(ck->sub, xy, 2 * (size_t)ck->nsub * sizeof(double));
    }
    uint32_t type;
    const void *pl;
    uint64_t len;
    int found = 0;
    while ((rc = gf_reader_next_raw(rd, &type, &pl, &len)) == GF_OK) {
        if (type != GF_REC_CHECKPOINT) continue;
        double t;
        uint64_t step;
        gf_item it[8];
        size_t ni;
        if (gf_reader_checkpoint(rd, pl, len, &t, &step, it, 8, &ni)) gt_die("%s: malformed checkpoint record", path);
        for (size_t i = 0; i < ni && i < 8; i++) {
            if (!strcmp(it[i].name, "state")) {
                ck->state = malloc(it[i].size + 1);
                if (!ck->state) gt_die("out of memory");
                memcpy(ck->state, it[i].data, it[i].size);
                ck->state_len = it[i].size;
            } else if (!strcmp(it[i].name, "meta") && it[i].size == sizeof ck->meta) {
                gs_le_get_u64(ck->meta, it[i].data, M_COUNT);
            } else if (!strcmp(it[i].name, "flight")) {
                ck->flight = malloc(it[i].size + 1);
                if (!ck->flight) gt_die("out of memory");
                memcpy(ck->flight, it[i].data, it[i].size);
                ck->flight_len = it[i].size;
            } else if (!strcmp(it[i].name, "output")) {
                free(ck->output);
                ck->output = strndup(it[i].data, it[i].size);
            } else if (!strcmp(it[i].name, "output-rel")) {
                free(rel);
                rel = strndup(it[i].data, it[i].size);
            } else if (!strcmp(it[i].name, "checkpoint-every") && it[i].size == 8) {
                gs_le_get_double(&ck->every, it[i].data, 1);
                ck->have_every = isfinite(ck->every) && ck->every >= 0;
            }
        }
        found = 1;
    }
    if (rc != GF_END) gt_die_reader(rd, rc);
    if (!found || !ck->state || !ck->output) gt_die("%s: not a gransim checkpoint", path);
    gf_reader_close(rd);
    /* the output beside the checkpoint (its folder copied or moved whole),
     * else where it was written; named beside the checkpoint when neither
     * is there */
    char *near = rel ? beside(path, rel) : NULL;
    if (near && (!access(near, F_OK) || access(ck->output, F_OK))) {
        free(ck->output);
        ck->output = near;
    } else {
        free(near);
    }
    free(rel);
}

/* ---- output ------------------------------------------------------------ */

/* 1 when both names are the same file (./b.gfr and b.gfr), so a resume into
 * it continues it instead of starting it anew. */
static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (!strcmp(a, b)) return 1;
    return !stat(a, &sa) && !stat(b, &sb) && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/* What finish_output found and did with the file a checkpoint vouches for. */
enum { FIN_WHOLE, FIN_DONE, FIN_BUSY, FIN_FAILED };

/* 1 when the stream at path is complete (its end record there), 0 when it
 * is cut short, damaged or unreadable; *last is the time of its last
 * readable frame (-inf if none). */
static int stream_complete(const char *path, double *last)
{
    gf_reader *rd = NULL;
    const char *paths[] = {path};
    int complete = 0;
    *last = -INFINITY;
    if (gf_reader_open(&rd, paths, 1) == GF_OK) {
        gf_frame f;
        int rrc;
        gf_reader_want(rd, 0);
        while ((rrc = gf_reader_next_frame(rd, &f)) == GF_OK) *last = f.time;
        complete = rrc == GF_END;
    }
    gf_reader_close(rd);
    return complete;
}

/* 1 when the first `bytes` bytes of path have CRC32 crc: the output the
 * checkpoint saw, not another stream put in its place. */
static int holds_vouched(const char *path, uint64_t bytes, uint32_t crc)
{
    FILE *f = fopen(path, "rb");
    unsigned char buf[1 << 16];
    uLong c = crc32(0, NULL, 0);
    while (f && bytes > 0) {
        size_t k = fread(buf, 1, bytes < sizeof buf ? (size_t)bytes : sizeof buf, f);
        if (k == 0) break;
        c = crc32(c, buf, (uInt)k);
        bytes -= k;
    }
    if (f) fclose(f);
    return f && bytes == 0 && (uint32_t)c == crc;
}

/* The file the checkpoint vouches for, cut short by a kill without its end
 * record, is cut back to those bytes and closed with its index and end
 * record; a complete stream (its end record there: a run stopped by a
 * signal, or one that finished) is left as it is.  Returns FIN_WHOLE (left
 * as it was), FIN_DONE (finished), FIN_BUSY (another process holds it:
 * *holder) or FIN_FAILED (gone, or damaged within those bytes: *err says
 * why); *last is the time of its last readable frame. */
static int finish_output(const run *r, const checkpoint *ck, double *last, long *holder, int *err)
{
    const char *path = ck->output;
    if (stream_complete(path, last)) {
        if (holds_vouched(path, ck->meta[M_BYTES], (uint32_t)ck->meta[M_CRC])) return FIN_WHOLE;
        *err = GF_ECRC; /* a complete stream, but not the one the checkpoint saw */
        return FIN_FAILED;
    }
    int fd = open(path, O_RDWR), rc = GF_ESYS;
    gf_writer *w = NULL;
    if (fd >= 0 && gt_lock_try(fd, holder)) {
        close(fd);
        return FIN_BUSY;
    }
    if (fd >= 0) {
        rc = gf_writer_resume(&w, fd, path, &r->wo, ck->meta[M_BYTES], (uint32_t)ck->meta[M_CRC]);
        if (!rc) rc = gf_writer_close(w);
        if (!rc && fsync(fd) && errno != EINVAL) rc = GF_ESYS;
        close(fd);
    }
    *err = rc;
    return rc ? FIN_FAILED : FIN_DONE;
}

/* Resuming into a new file after a kill: the file the checkpoint vouches
 * for is finished at those bytes (finish_output), so that it and the new
 * file, read in order (gframe cat FIRST NEW), give the frames of an
 * uninterrupted run; the frames it held past the checkpoint are computed
 * again into the new file.  When that file cannot be finished the run
 * still goes on, with a warning saying which of its frames to keep. */
static void finish_previous(const run *r, const checkpoint *ck)
{
    const char *prev = ck->output;
    double t = (double)ck->meta[M_STEP] * r->sim.m.dt, last;
    long holder = 0;
    int err = 0;
    switch (finish_output(r, ck, &last, &holder, &err)) {
    case FIN_WHOLE:
        if (last > t * (1 + 1e-12))
            gt_warn("%s: complete, with frames past the checkpoint's t = %.9g s that the new file repeats: read "
                    "the two with gframe cat --to %.9g for the first",
                    prev, t, t);
        break;
    case FIN_BUSY:
        gt_warn("%s: in use by process %ld: not finished; keep only its frames before t = %.9g s", prev, holder, t);
        break;
    case FIN_FAILED:
        gt_warn("%s: cannot finish it at the %llu bytes (CRC32 %08x) the checkpoint vouches for (%s): keep only its "
                "frames before t = %.9g s (gframe cat --to) before reading it with the new file",
                prev, (unsigned long long)ck->meta[M_BYTES], (unsigned)ck->meta[M_CRC], vouch_why(err), t);
        break;
    }
}

/* Resuming a finished run (its final checkpoint) with nothing left to do:
 * a kill between that checkpoint and the output's end record leaves the
 * output without its index and end record, so it is finished here; exit 0
 * only when the output is whole. */
static void finish_complete(run *r, const checkpoint *ck)
{
    if (!strcmp(ck->output, "-")) return;
    if (r->checkpoint) gt_ckpt_lock(&r->ckl, r->checkpoint); /* one writer, as in open_output */
    double last;
    long holder = 0;
    int err = 0;
    switch (finish_output(r, ck, &last, &holder, &err)) {
    case FIN_DONE:
        if (!r->quiet) gt_warn("%s: finished with the index and end record a kill had cut off", ck->output);
        break;
    case FIN_BUSY:
        gt_die("%s: in use by process %ld", ck->output, holder);
    case FIN_FAILED:
        gt_die("%s: the run is complete by its checkpoint, but its output cannot be finished at the %llu bytes (CRC32 "
               "%08x) the checkpoint vouches for (%s)",
               ck->output, (unsigned long long)ck->meta[M_BYTES], (unsigned)ck->meta[M_CRC], vouch_why(err));
    }
}

static void open_output(run *r, int argc, char **argv, const checkpoint *ck)
{
    gf_scene *s = gf_scene_dup(r->scene);
    if (!s || gf_scene_add_history(s, "gransim", GT_VERSION, argc, argv)) gt_die("out of memory");
    const char *path = r->output;
    int rc;
    /* one writer per file: the checkpoint, then the output, are locked
     * before either is changed, so a second run stops here touching nothing */
    if (r->checkpoint) gt_ckpt_lock(&r->ckl, r->checkpoint);
    if (!strcmp(path, "-")) {
        if (ck && !strcmp(ck->output, "-"))
            gt_usage("the checkpointed run wrote to standard output, which cannot be continued: give -o FILE");
        gt_output_open(&r->out, NULL, 1);
        r->out_fd = 1;
        r->output = "(stdout)"; /* its name in messages */
        rc = gf_writer_open(&r->w, 1, "(stdout)", s, &r->wo);
    } else if (ck && same_file(path, ck->output)) {
        /* continue the same file: cut back to what the checkpoint saw */
        r->out_fd = open(path, O_RDWR);
        if (r->out_fd < 0)
            gt_die("%s: %s%s", path, strerror(errno),
                   errno == ENOENT ? " (the output this checkpoint continues; to go on into another file, give -o FILE)"
                                   : "");
        gt_lock_or_die(r->out_fd, path);
        /* a complete stream with frames past the checkpoint was extended
         * by a later run that left no newer checkpoint here: cutting it
         * back would lose those frames */
        double last, t = (double)ck->meta[M_STEP] * r->sim.m.dt;
        if (stream_complete(path, &last) && last > t * (1 + 1e-12) &&
            holds_vouched(path, ck->meta[M_BYTES], (uint32_t)ck->meta[M_CRC]))
            gt_die("%s: complete, with frames to t = %.9g s, past the checkpoint's t = %.9g s (a later run extended "
                   "it and left no newer checkpoint): not cut back; resume into a new file with -o, and read the two "
                   "with gframe cat --to %.9g for this one",
                   path, last, t, t);
        rc = gf_writer_resume(&r->w, r->out_fd, path, &r->wo, ck->meta[M_BYTES], (uint32_t)ck->meta[M_CRC]);
        if (rc == GF_ECRC || rc == GF_ETRUNC || rc == GF_EFORMAT || rc == GF_EMAGIC || rc == GF_EVERSION)
            gt_die("%s: does not hold the %llu bytes (CRC32 %08x) the checkpoint vouches for (%s): resume into a new "
                   "file with -o",
                   path, (unsigned long long)ck->meta[M_BYTES], (unsigned)ck->meta[M_CRC], vouch_why(rc));
    } else {
        /* a continuation in a new file: its frames go on from the checkpoint,
         * and the file the checkpoint vouches for is finished at those bytes */
        if (ck && strcmp(ck->output, "-")) finish_previous(r, ck);
        r->new_file = ck != NULL;
        r->out_fd = open(path, O_RDWR | O_CREAT, 0666); /* emptied once locked */
        if (r->out_fd < 0) gt_die("%s: %s", path, strerror(errno));
        gt_lock_or_die(r->out_fd, path);
        struct stat st;
        if (!fstat(r->out_fd, &st) && S_ISREG(st.st_mode) && ftruncate(r->out_fd, 0))
            gt_die("%s: %s", path, strerror(errno));
        rc = gf_writer_open(&r->w, r->out_fd, path, s, &r->wo);
        if (!rc && r->sim.s.nsub) rc = gf_writer_put_substrate(r->w, r->sim.s.nsub, r->sim.s.sub);
    }
    if (r->out_fd != 1) r->output_abs = realpath(path, NULL);
    if (r->out_fd != 1 && r->output_abs && r->checkpoint) {
        char *dir = dirname_abs(r->checkpoint);
        size_t dl = dir ? strlen(dir) : 0;
        if (dir && !strncmp(r->output_abs, dir, dl) && r->output_abs[dl] == '/') r->output_rel = strdup(r->output_abs + dl + 1);
        free(dir);
    }
    if (rc) gt_die("%s: %s", path, why(rc));
    if (!strcmp(path, "-") && r->sim.s.nsub && (rc = gf_writer_put_substrate(r->w, r->sim.s.nsub, r->sim.s.sub)))
        gt_die("(stdout): %s", gf_strerror(rc));
    gf_scene_free(s);
}

static void write_frame(run *r)
{
    gs_state *s = &r->sim.s;
    const double *pos, *vel, *omega;
    gs_sim_view(&r->sim, &pos, &vel, &omega);
    gf_frame f = {.time = (double)s->step * r->sim.m.dt, .step = s->step, .n = s->n, .fields = r->fields,
                  .data = {(double *)pos, (double *)vel, (double *)omega}}; /* only read */
    int rc = gf_writer_put_frame(r->w, &f);
    if (rc == GF_EPIPE) {
        /* our reader went away: keep what we can, end quietly */
        write_checkpoint(r);
        exit(GT_EXIT_OK);
    }
    if (rc == GF_ERANGE) gt_die("step %llu: a value beyond the quant encoding's range (use --encoding f64)", (unsigned long long)s->step);
    if (rc) gt_die("%s: %s", r->output, why(rc));
    r->frame_k++;
}

static uint64_t frame_step(const run *r, uint64_t k) { return r->first_step + k * r->every_steps; }

/* ---- reports ----------------------------------------------------------- */

static void report_start(const run *r)
{
    const gs_model *m = &r->sim.m;
    if (!r->sim.s.nsub)
        gt_warn("no --substrate: a flat floor, on which the gas loses its horizontal motion (the paper's rough floor "
                "is made by mksubstrate)");
    gt_warn("%u grains, %u scatterers, L = %g cm, Gamma = %.3g, dt = %.3g s, %.6g s transient + %.6g s recorded",
            r->sim.s.n, r->sim.s.nsub, m->L, m->amplitude * m->w * m->w / (m->gravity > 0 ? m->gravity : 1), m->dt,
            r->transient, r->time);
    /* What make bench's work-precision table measured (bench/work_precision.sh). */
    if (m->dt > m->tn / GS_DT_ACCURATE_DIV)
        gt_warn("dt = t_n/%.3g is coarse: at t_n/10 T_g came out 4%% off the t_n/400 value (3 statistical errors of a "
                "4 s run) and single restitutions up to 0.06 off; t_n/%g and finer stayed within the errors",
                m->tn / m->dt, GS_DT_ACCURATE_DIV);
    for (int k = 0; k < GS_NTYPES; k++) {
        if (k == GS_SCATTERER && !r->sim.s.nsub) continue;
        if (k == GS_CEILING) continue; /* same law as the floor */
        double e, tc;
        gs_clamped_restitution(m->tn, m->en[k], &e, &tc);
        gt_warn("%s%s: nominal e_n %.4g gives restitution %.4f, contact %.3f t_n", type_name[k],
                k == GS_FLOOR ? " and ceiling" : "", m->en[k], e, tc / m->tn);
        /* a clamped contact far shorter than t_n (a tiny nominal e_n) is as
         * coarsely resolved as a coarse dt, though dt itself is fine */
        if (m->dt <= m->tn / GS_DT_ACCURATE_DIV && tc / m->dt < GS_DT_ACCURATE_DIV)
            gt_warn("%s contacts last only %.1f steps (fewer than the %g of a t_n/%g step): their restitution is "
                    "coarsely resolved; use a smaller dt", type_name[k], tc / m->dt, GS_DT_ACCURATE_DIV,
                    GS_DT_ACCURATE_DIV);
    }
}

/* The progress line: rewritten in place on a terminal (tty), one line
 * each time otherwise, like a log. */
static void progress(const run *r, double now, int tty)
{
    const gs_model *m = &r->sim.m;
    double t = (double)r->sim.s.step * m->dt, tend = (double)r->step_end * m->dt;
    double rate = (double)(r->sim.s.step - r->step0) * m->dt / fmax(now - r->wall0, 1e-9);
    double eta = rate > 0 ? (tend - t) / rate : 0;
    fprintf(stderr, "%sgransim: t = %.3f s (%.1f%%), %.3g simulated s per wall s, ETA %d:%02d:%02d%s", tty ? "\r" : "", t,
            tend > 0 ? 100 * t / tend : 100, rate, (int)(eta / 3600), (int)fmod(eta / 60, 60), (int)fmod(eta, 60),
            tty ? " " : "\n");
}

/* Has the reader of standard output gone away?  A pipe whose read end is
 * closed polls POLLERR: noticed within a check, not at the next frame (the
 * transient writes none for seconds). */
static int reader_gone(const run *r)
{
    if (r->out_fd != 1) return 0;
    struct pollfd p = {1, 0, 0};
    return poll(&p, 1, 0) == 1 && (p.revents & (POLLERR | POLLHUP));
}

/* The summary of this invocation's work (of the steps since a resume, too:
 * the rates and fractions must match the wall time and the counters that
 * start from zero at every start); the largest overlaps are the run's. */
static void report_end(const run *r, double elapsed)
{
    const gs_model *m = &r->sim.m;
    gs_counters d = r->sim.c, *c = &d;
    d.steps -= r->c0.steps;
    d.grain_steps -= r->c0.grain_steps;
    d.grain_steps_in_contact -= r->c0.grain_steps_in_contact;
    d.grain_steps_searched -= r->c0.grain_steps_searched;
    d.sleeps -= r->c0.sleeps;
    for (int k = 0; k < GS_NTYPES; k++) d.contacts[k] -= r->c0.contacts[k];
    uint64_t steps = c->steps ? c->steps : 1;
    if (r->step0 > 0 && r->c0.steps > 0)
        gt_warn("resumed at t = %.9g s: the figures below are of the steps since", (double)r->step0 * m->dt);
    gt_warn("%llu steps in %.2f s wall: %.1f ns per grain-step, %.4g simulated s per wall s", (unsigned long long)c->steps,
            elapsed, 1e9 * elapsed / (double)(c->grain_steps ? c->grain_steps : 1), (double)c->steps * m->dt / fmax(elapsed, 1e-9));
    for (int k = 0; k < GS_NTYPES; k++)
        gt_warn("%-16s %.4f contacts per step, largest overlap %.3g sigma", type_name[k], (double)c->contacts[k] / (double)steps,
                c->max_overlap[k] / m->sigma);
    double gs = (double)(c->grain_steps ? c->grain_steps : 1);
    gt_warn("grain-steps with a contact: %.4f %%; searched for contacts: %.3f %%",
            100.0 * (double)c->grain_steps_in_contact / gs, 100.0 * (double)c->grain_steps_searched / gs);
    if (r->sim.rebuilds)
        gt_warn("neighbour lists built %llu times, every %.0f steps on average", (unsigned long long)r->sim.rebuilds,
                (double)c->steps / (double)r->sim.rebuilds);
    if (r->sim.pair_refreshes || r->sim.scat_refreshes)
        gt_warn("neighbour lists renewed one grain at a time: %llu pair lists, %llu scatterer lists",
                (unsigned long long)r->sim.pair_refreshes, (unsigned long long)r->sim.scat_refreshes);
    if (r->sim.integrator == GS_JUMP)
        gt_warn("free flights in closed form: %llu, %.0f steps long on average", (unsigned long long)c->sleeps,
                (double)(c->grain_steps - c->grain_steps_searched) / (double)(c->sleeps ? c->sleeps : 1));
}

static void fail_report(run *r)
{
    const gs_failure *f = &r->sim.fail;
    write_checkpoint(r);
    int rc = gf_writer_close(r->w); /* keep the frames so far, with a proper end */
    (void)rc;
    if (f->code == GS_ENOMEM) gt_die("step %llu: out of memory for the neighbour lists", (unsigned long long)f->step);
    if (f->code == GS_ENAN)
        gt_die("step %llu (t = %.9g s): grain %u has a non-finite acceleration; the frames so far are kept",
               (unsigned long long)f->step, (double)f->step * r->sim.m.dt, f->i);
    if (f->type == GS_SPHERE)
        gt_die("step %llu (t = %.9g s): grains %u and %u overlap by %.3g sigma (limit %g, --max-overlap); frames so far kept",
               (unsigned long long)f->step, (double)f->step * r->sim.m.dt, f->i, f->j, f->overlap / r->sim.m.sigma,
               r->sim.max_overlap_frac);
    gt_die("step %llu (t = %.9g s): grain %u overlaps the %s%s%.0u by %.3g sigma (limit %g, --max-overlap); frames so far kept",
           (unsigned long long)f->step, (double)f->step * r->sim.m.dt, f->i, type_name[f->type] + 7,
           f->type == GS_SCATTERER ? " " : "", f->type == GS_SCATTERER ? f->j : 0, f->overlap / r->sim.m.sigma,
           r->sim.max_overlap_frac);
}

/* ---- main -------------------------------------------------------------- */

/* A checkpoint must be a file we can create: refused at start, not when the
 * first checkpoint is due (or at SIGINT, when nothing else can be saved). */
static void check_checkpoint_path(const char *path)
{
    struct stat st;
    if (!stat(path, &st) && S_ISDIR(st.st_mode))
        gt_usage("--checkpoint %s is a directory: name a file (e.g. %s/run.ckpt)", path, path);
    size_t len = strlen(path);
    char *dir = malloc(len + 2);
    if (!dir) gt_die("out of memory");
    memcpy(dir, path, len + 1);
    char *slash = strrchr(dir, '/');
    if (!slash) strcpy(dir, ".");
    else if (slash == dir) dir[1] = 0;
    else *slash = 0;
    if (stat(dir, &st) || !S_ISDIR(st.st_mode)) gt_die("cannot write checkpoint %s: %s: %s", path, dir,
                                                          stat(dir, &st) ? strerror(errno) : "not a directory");
    if (access(dir, W_OK | X_OK)) gt_die("cannot write checkpoint %s: %s: %s", path, dir, strerror(errno));
    free(dir);
}

/* The options the user gave (command line or --scene) stand: resolve() and
 * the comparison of the resolved scene with the checkpoint's then refuse any
 * that would change the run, whatever its spelling (--tn 7.1e-5 repeats
 * 7.1e-05; --phi 0.15 repeats the n it gave).  The others come from the
 * checkpoint, except those a given option sets by default, so that a changed
 * --phi, --gamma or --mu is not hidden behind the recorded n, amplitude or
 * mu-*.  The substrate and the initial state travel inside the checkpoint: a
 * different --substrate or --init is refused here. */
static void apply_checkpoint_scene(gt_opts *o, const gf_scene *s)
{
    int np = 0;
    while (params[np].key) np++;
    int *user = malloc((size_t)np * sizeof *user);
    if (!user) gt_die("out of memory");
    for (int i = 0; i < np; i++) user[i] = o->given[i] > 0;
    for (int i = 0; i < np; i++) {
        const char *key = params[i].key;
        if (!(params[i].flags & GT_RECORDED)) continue;
        const char *v = gf_scene_get(s, key);
        if (user[i]) {
            if ((!strcmp(key, "substrate") || !strcmp(key, "init")) && (!v || strcmp(v, o->value[i])))
                gt_usage("--%s cannot change when resuming (the checkpoint has %s)", key, v ? v : "none");
            continue;
        }
        int by_default = 0;
        if (params[i].from)
            for (int j = 0; j < np; j++)
                if (user[j] && !strcmp(params[j].key, params[i].from)) by_default = 1;
        if (!v || by_default) continue; /* not recorded (--mu), or set by a given option */
        free(o->value[i]);
        o->value[i] = strdup(v);
        if (!o->value[i]) gt_die("out of memory");
        o->given[i] = 1;
    }
    free(user);
}

int main(int argc, char **argv)
{
    gt_opts o;
    gt_parse(&o, &tool, argc, argv);
    if (o.nargs) gt_usage("unexpected argument '%s'", o.args[0]);
    static run r;
    checkpoint ck, *ckp = NULL;
    if (gt_str(&o, "resume")) {
        read_checkpoint(gt_str(&o, "resume"), &ck);
        ckp = &ck;
        /* a checkpoint from before --plate-friction ran the contact law */
        if (!gf_scene_get(ck.scene, "plate-friction") && gf_scene_set(ck.scene, "plate-friction", "contact"))
            gt_die("out of memory");
        apply_checkpoint_scene(&o, ck.scene);
        /* checkpoint as often as the run that wrote the checkpoint did */
        for (int i = 0; params[i].key; i++)
            if (!strcmp(params[i].key, "checkpoint-every") && !o.given[i] && ck.have_every) {
                char buf[40];
                snprintf(buf, sizeof buf, "%.17g", ck.every);
                free(o.value[i]);
                o.value[i] = strdup(buf);
                if (!o.value[i]) gt_die("out of memory");
            }
        /* the substrate and the state travel inside the checkpoint */
        for (int i = 0; params[i].key; i++)
            if (!strcmp(params[i].key, "substrate") || !strcmp(params[i].key, "init")) {
                free(o.value[i]);
                o.value[i] = NULL;
            }
        resume_scene = ck.scene;
    }
    resolve(&r, &o);
    if (ckp) {
        r.sim.s.nsub = ck.nsub;
        r.sim.s.sub = ck.sub;
        put_num(&r, "n-scatterers", ck.nsub);
        const char *keep[] = {"substrate", "substrate-seed", "init"};
        for (int k = 0; k < 3; k++)
            if (gf_scene_get(ck.scene, keep[k])) put_str(&r, keep[k], gf_scene_get(ck.scene, keep[k]));
        /* the recorded time is not physics: a finished run can be extended */
        if (gf_scene_set(ck.scene, "time", gf_scene_get(r.scene, "time"))) gt_die("out of memory");
        const char *diff = NULL;
        if (!gf_scene_same(r.scene, ck.scene, &diff)) {
            const char *was = diff ? gf_scene_get(ck.scene, diff) : NULL, *now = diff ? gf_scene_get(r.scene, diff) : NULL;
            /* a scene key that another option sets: name the option given */
            const char *via = NULL;
            if (diff && !strcmp(diff, "amplitude") && gt_given(&o, "gamma")) via = " (set by --gamma)";
            if (diff && !strcmp(diff, "n") && gt_given(&o, "phi")) via = " (set by --phi)";
            gt_usage("%s: the options given change '%s'%s from %s to %s: physics options cannot change when resuming",
                     gt_str(&o, "resume"), diff ? diff : "?", via ? via : "", was ? was : "none", now ? now : "none");
        }
    }
    r.quiet = gt_flag(&o, "quiet");
    r.progress_every = gt_num(&o, "progress-every", 0, 1e9);
    r.checkpoint = gt_str(&o, "checkpoint");
    if (r.checkpoint) check_checkpoint_path(r.checkpoint);
    r.output = gt_str(&o, "output");
    if (ckp && !gt_given(&o, "output")) r.output = ck.output;
    gs_state *s = &r.sim.s;
    alloc_state(s);
    gt_rng_seed(&r.rng, r.seed);
    if (ckp) {
        if (ck.state_len != gs_state_bytes(s->n))
            gt_die("%s: checkpoint state does not match %u grains", gt_str(&o, "resume"), s->n);
        gs_state_unpack(s, ck.state);
        s->step = ck.meta[M_STEP];
        r.frame_k = ck.meta[M_FRAME];
        for (int k = 0; k < 4; k++) r.rng.s[k] = ck.meta[M_RNG0 + k];
    } else if (gt_str(&o, "init")) {
        load_init(&r, gt_str(&o, "init"));
    } else {
        place_random(&r);
    }
    if (gs_sim_init(&r.sim)) gt_die("out of memory");
    if (ckp) {
        gs_counters_unpack(&r.sim.c, &ck.meta[M_COUNTERS]);
        int rc = gs_sim_resume(&r.sim, ck.flight, ck.flight_len);
        if (rc == GS_ECHECKPOINT)
            gt_die("%s: checkpoint's free-flight state does not fit %u grains at step %llu", gt_str(&o, "resume"), s->n,
                   (unsigned long long)s->step);
        if (rc) gt_die("out of memory");
    } else if (gs_sim_prime(&r.sim)) {
        gt_die("out of memory");
    }
    signal(SIGPIPE, SIG_IGN);
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    if (ckp && s->step >= r.step_end) {
        /* a finished run (its final checkpoint), or one asked to end before
         * where the checkpoint is */
        double tck = (double)s->step * r.sim.m.dt, tend = (double)r.step_end * r.sim.m.dt;
        if (s->step > r.step_end)
            gt_usage("%s: the checkpoint is at t = %.9g s, after the end asked for (t = %.9g s): give a longer --time",
                     gt_str(&o, "resume"), tck, tend);
        if (r.frame_k >= r.nframes) {
            finish_complete(&r, &ck);
            if (!r.quiet)
                gt_warn("%s: the run is complete (t = %.9g s): nothing to do; give a longer --time to extend it",
                        gt_str(&o, "resume"), tck);
            return GT_EXIT_OK;
        }
    }
    open_output(&r, argc, argv, ckp);
    /* a continuation in a new file checkpoints at once, so that after a
     * further kill the checkpoint names the file that holds the run */
    if (r.new_file && write_checkpoint(&r) == GF_EPIPE) return GT_EXIT_OK;
    /* the header goes down a pipe at once: a reader that wants only it (or
     * only its first bytes) has it before the transient, and leaves */
    if (r.out_fd == 1) {
        int fl = gf_writer_flush(r.w);
        if (fl == GF_EPIPE) return GT_EXIT_OK;
        if (fl) gt_die("(stdout): %s", why(fl));
    }
    if (!r.quiet) report_start(&r);
    int tty = isatty(2) && !r.quiet;
    /* progress lines: in place on a terminal twice a second, else one a line
     * every --progress-every wall seconds */
    double progress_gap = tty ? 0.5 : (!r.quiet && r.progress_every > 0 ? r.progress_every : INFINITY);
    r.wall0 = wall();
    r.step0 = s->step;
    r.c0 = r.sim.c;
    double last_progress = r.wall0, last_poll = r.wall0;
    uint64_t next_frame = r.frame_k < r.nframes ? frame_step(&r, r.frame_k) : UINT64_MAX;
    while (next_frame == s->step && r.frame_k < r.nframes) {
        write_frame(&r);
        next_frame = r.frame_k < r.nframes ? frame_step(&r, r.frame_k) : UINT64_MAX;
    }
    /* a hand-made initial state may put grains into each other or into the
     * scatterers: the first step's overlaps say so (the guard stops a run only
     * past --max-overlap) */
    int check_init = gt_str(&o, "init") && r.step0 == 0;
    while (s->step < r.step_end) {
        if (gs_sim_step(&r.sim)) fail_report(&r);
        if (check_init) {
            check_init = 0;
            initial_overlaps(&r, gt_str(&o, "init"));
        }
        while (s->step == next_frame && r.frame_k < r.nframes) {
            write_frame(&r);
            next_frame = r.frame_k < r.nframes ? frame_step(&r, r.frame_k) : UINT64_MAX;
        }
        if (r.ckpt_steps && s->step % r.ckpt_steps == 0 && s->step < r.step_end && write_checkpoint(&r) == GF_EPIPE)
            return GT_EXIT_OK; /* our reader went away (as in write_frame) */
        if (stop_signal) {
            write_checkpoint(&r);
            int rc = gf_writer_close(r.w);
            if (tty) fputc('\n', stderr);
            gt_warn("stopped by signal %d at t = %.9g s%s%s; %s", (int)stop_signal, (double)s->step * r.sim.m.dt,
                    r.checkpoint ? ", checkpoint in " : "", r.checkpoint ? r.checkpoint : "",
                    rc ? gf_strerror(rc) : "output closed cleanly");
            return 128 + (int)stop_signal;
        }
        if ((s->step & 4095) == 0) {
            double now = wall();
            if (now - last_progress >= progress_gap) {
                progress(&r, now, tty);
                last_progress = now;
            }
            if (now - last_poll > 0.25) {
                last_poll = now;
                if (reader_gone(&r)) {
                    /* as at EPIPE in write_frame: keep what we can, end quietly */
                    write_checkpoint(&r);
                    return GT_EXIT_OK;
                }
            }
        }
    }
    /* the final checkpoint: a finished run can be extended (--resume with a
     * longer --time) */
    if (write_checkpoint(&r) == GF_EPIPE) return GT_EXIT_OK;
    int rc = gf_writer_close(r.w);
    if (rc == GF_EPIPE) return GT_EXIT_OK;
    if (rc) gt_die("%s: %s", r.output, why(rc));
    /* fsync: EINVAL means a device such as /dev/null, nothing to make durable */
    if (r.out_fd != 1 && ((fsync(r.out_fd) && errno != EINVAL) || close(r.out_fd))) gt_die("%s: %s", r.output, strerror(errno));
    if (tty) fputc('\n', stderr);
    if (!r.quiet) report_end(&r, wall() - r.wall0);
    gs_sim_free(&r.sim);
    gf_scene_free(r.scene);
    gt_opts_free(&o);
    return 0;
}

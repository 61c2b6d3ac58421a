/* gransim -- the dynamics of a vertically shaken quasi-2D granular gas over a
 * floor of fixed scatterers (MODEL.md), written as a frame stream.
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
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "gframe.h"
#include "gs_sim.h"
#include "gt_rng.h"
#include "gtool.h"

/* Parameters that describe the run (recorded in the scene) come first; the
 * I/O ones after "output" are not part of the physics and are not recorded. */
static const gt_param params[] = {
    {"L", GT_NUM, "16", "cm", "side of the periodic square box", 0},
    {"n", GT_INT, NULL, "", "number of grains (default: from --phi)", 0},
    {"phi", GT_NUM, "0.15", "", "packing fraction N pi sigma^2 / (4 L^2)", 0},
    {"sigma", GT_NUM, "0.44", "cm", "grain diameter", 0},
    {"density", GT_NUM, "7.8", "g/cm^3", "grain density (steel)", 0},
    {"gap", GT_NUM, NULL, "cm", "plate separation h (default 1.6 sigma + sigma_hs/4)", 0},
    {"freq", GT_NUM, "60", "Hz", "drive frequency f", 0},
    {"amplitude", GT_NUM, NULL, "cm", "drive amplitude A (default: from --gamma)", 0},
    {"gamma", GT_NUM, "3.5", "", "dimensionless acceleration (2 pi f)^2 A / g", 0},
    {"tn", GT_NUM, "7.1e-5", "s", "collision time t_n of every contact", 0},
    {"en", GT_NUM, "0.36", "", "restitution sphere-sphere", 0},
    {"en-scatterer", GT_NUM, NULL, "", "restitution sphere-scatterer (default: --en)", 0},
    {"en-plate", GT_NUM, "0.878", "", "restitution sphere-plate (floor and ceiling)", 0},
    {"restitution", GT_STR, "nominal", "", "nominal: e_n sets the damping as in the paper; real: e_n is the restitution the clamped law must produce", 0},
    {"mu", GT_NUM, "0.25", "", "Coulomb friction of every surface", 0},
    {"mu-sphere", GT_NUM, NULL, "", "friction sphere-sphere (default: --mu)", 0},
    {"mu-scatterer", GT_NUM, NULL, "", "friction sphere-scatterer (default: --mu)", 0},
    {"mu-floor", GT_NUM, NULL, "", "friction sphere-floor (default: --mu)", 0},
    {"mu-ceiling", GT_NUM, NULL, "", "friction sphere-ceiling (default: --mu)", 0},
    {"friction", GT_STR, "capped", "", "capped: |F_t| <= 0.1 m_t |v_t| / dt, so sliding stops without chatter; pure: the plain Coulomb law", 0},
    {"plate-friction", GT_STR, "contact", "", "which velocity the floor's and ceiling's friction acts on: contact (the contact point's, v - R w x n: rigid-body mechanics) or centre (the grain's centre, v: gives the paper's VDF peak, not energy-consistent)", 0},
    {"gravity", GT_NUM, "981", "cm/s^2", "gravitational acceleration", 0},
    {"dt", GT_NUM, NULL, "s", "time step (default t_n/100)", 0},
    {"transient", GT_NUM, "10", "s", "simulated time before recording starts", 0},
    {"time", GT_NUM, "40", "s", "simulated time recorded", 0},
    {"every", GT_NUM, "0.01", "s", "time between frames", 0},
    {"fields", GT_STR, "pos,vel,omega", "", "fields written: pos, vel, omega", 0},
    {"encoding", GT_STR, "quant", "", "f64, f32 or quant, or per field: pos=quant,vel=f32", 0},
    {"quantum-pos", GT_NUM, GF_XSTR(GF_QUANTUM_POS), "cm", "position step of the quant encoding", 0},
    {"quantum-vel", GT_NUM, GF_XSTR(GF_QUANTUM_VEL), "cm/s", "velocity step of the quant encoding", 0},
    {"quantum-omega", GT_NUM, GF_XSTR(GF_QUANTUM_OMEGA), "rad/s", "angular velocity step of the quant encoding", 0},
    {"key-interval", GT_INT, "100", "frames", "a key frame (no delta coding) every this many", 0},
    {"level", GT_INT, "6", "", "deflate level, 1 (fast) to 9 (small)", 0},
    {"seed", GT_INT, "1", "", "seed of the initial conditions", 0},
    {"substrate", GT_STR, NULL, "", "substrate stream from mksubstrate (default: a flat floor)", 0},
    {"init", GT_STR, NULL, "", "initial state: the first frame of this stream (default: random)", 0},
    {"max-overlap", GT_NUM, "0.05", "sigma", "stop when an overlap exceeds this fraction of sigma", 0},
    {"output", GT_STR, "-", "", "output stream file", 'o'},
    {"checkpoint", GT_STR, NULL, "", "checkpoint file, written atomically", 0},
    {"checkpoint-every", GT_NUM, "0", "s", "simulated time between checkpoints (0: only on SIGINT/SIGTERM)", 0},
    {"resume", GT_STR, NULL, "", "continue the run saved in this checkpoint", 0},
    {"quiet", GT_FLAG, NULL, "", "no start-up report, progress line or summary", 'q'},
    {"integrator", GT_STR, "jump", "", "jump: grains provably in free flight advanced in closed form (equal to plain up to rounding); skip: their contact search skipped, each step still taken (the same bits as plain); plain: every grain searched every step", 0},
    {NULL}};
#define FIRST_IO_PARAM "output"

static const gt_tool tool = {"gransim", "[OPTION...] [-o OUT]",
                             "Simulate the shaken quasi-2D granular gas of the paper and write a frame stream "
                             "(gframe(5)). Defaults are the paper's values.",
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
    const char *output, *checkpoint;
    gf_writer *w;
    int out_fd;
    gt_ckpt ckl;              /* one writer per checkpoint: its lock */
    gt_output out;            /* stdout case */
    double wall0;
    uint64_t step0;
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

static const char *const type_name[GS_NTYPES] = {"sphere-sphere", "sphere-scatterer", "sphere-floor", "sphere-ceiling"};

/* ---- parameters -------------------------------------------------------- */

static int is_io_param(const char *key)
{
    int io = 0;
    for (const gt_param *p = params; p->key; p++) {
        if (!strcmp(p->key, FIRST_IO_PARAM)) io = 1;
        if (!strcmp(p->key, key)) return io;
    }
    return 0;
}

static double opt_or(const gt_opts *o, const char *key, double fallback, double lo, double hi)
{
    return gt_str(o, key) ? gt_num(o, key, lo, hi) : fallback;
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
    double en = gt_num(o, "en", 0, 1), enh = opt_or(o, "en-scatterer", en, 0, 1), enp = gt_num(o, "en-plate", 0, 1);
    if (!(en > 0) || !(enh > 0) || !(enp > 0)) gt_usage("restitution coefficients must lie in (0, 1]");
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
    put_str(r, "friction", fr);
    put_str(r, "plate-friction", pf);
    /* jump rounds differently from plain and skip (which give the same bits):
     * a resumed run must go on with the same integrator */
    const char *integ = gt_str(o, "integrator");
    if (strcmp(integ, "jump") && strcmp(integ, "skip") && strcmp(integ, "plain"))
        gt_usage("--integrator: 'jump', 'skip' or 'plain', not '%s'", integ);
    r->sim.jump = !strcmp(integ, "jump");
    r->sim.skip = !strcmp(integ, "skip");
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
}

/* ---- initial state ----------------------------------------------------- */

static void alloc_state(gs_state *s)
{
    s->b = calloc((size_t)s->n + 1, sizeof *s->b);
    s->w = calloc((size_t)s->n + 1, sizeof *s->w);
    if (!s->b || !s->w) gt_die("out of memory");
}

/* The checkpoint keeps the state as five arrays of 3 n values: pos, vel,
 * omega, acc, alpha.  Field a of grain i: */
static double *state_field(gs_state *s, uint32_t i, int a)
{
    switch (a) {
    case 0: return s->b[i].pos;
    case 1: return s->b[i].vel;
    case 2: return s->w[i].omega;
    case 3: return s->b[i].acc;
    default: return s->w[i].alpha;
    }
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

/* Checkpoint items are little-endian, 8 bytes per number. */
static void put_le_u64s(unsigned char *p, const uint64_t *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        for (int b = 0; b < 8; b++) p[8 * i + b] = (unsigned char)(v[i] >> (8 * b));
}

static void get_le_u64s(uint64_t *v, const unsigned char *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t u = 0;
        for (int b = 7; b >= 0; b--) u = (u << 8) | p[8 * i + b];
        v[i] = u;
    }
}

static void put_le_doubles(unsigned char *p, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t u;
        memcpy(&u, &v[i], 8);
        put_le_u64s(p + 8 * i, &u, 1);
    }
}

static void get_le_doubles(double *v, const unsigned char *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t u;
        get_le_u64s(&u, p + 8 * i, 1);
        memcpy(&v[i], &u, 8);
    }
}

/* The jump integrator's "flight" item: who sleeps since when until when,
 * where the lists were built, and which certificates rely on free
 * neighbours (the state item holds the sleepers' anchors).  n u64 anchors,
 * n u64 wake steps, 2 n doubles ref, 2 n doubles sref, n relies bytes. */
#define FLIGHT_BYTES(n) ((size_t)(n) * 49)

static void pack_flight(unsigned char *p, const gs_sim *sim)
{
    size_t n = sim->s.n;
    for (size_t i = 0; i < n; i++) {
        const gs_grain *g = &sim->g[i];
        put_le_u64s(p + 8 * i, &g->anchor, 1);
        put_le_u64s(p + 8 * (n + i), &g->wake, 1);
        put_le_doubles(p + 16 * (n + i), g->ref, 2);
        put_le_doubles(p + 16 * (2 * n + i), g->sref, 2);
        p[48 * n + i] = g->relies;
    }
}

/* 0, or -1 when the wake steps do not fit the checkpoint's step. */
static int unpack_flight(gs_sim *sim, const unsigned char *p)
{
    size_t n = sim->s.n;
    for (size_t i = 0; i < n; i++) {
        gs_grain *g = &sim->g[i];
        get_le_u64s(&g->anchor, p + 8 * i, 1);
        get_le_u64s(&g->wake, p + 8 * (n + i), 1);
        get_le_doubles(g->ref, p + 16 * (n + i), 2);
        get_le_doubles(g->sref, p + 16 * (2 * n + i), 2);
        g->relies = p[48 * n + i];
    }
    for (size_t i = 0; i < n; i++)
        if (sim->g[i].wake && (sim->g[i].wake <= sim->s.step || sim->g[i].anchor > sim->s.step)) return -1;
    return 0;
}

/* The "meta" item: the integers a resumed run needs, little-endian u64. */
enum { M_STEP, M_FRAME, M_BYTES, M_CRC, M_RNG0, M_RNG1, M_RNG2, M_RNG3, M_CSTEPS, M_CGS, M_CGSC, M_C0, M_C1, M_C2, M_C3,
       M_O0, M_O1, M_O2, M_O3, M_COUNT };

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
    size_t m = 3 * (size_t)s->n;
    unsigned char *state = malloc(5 * m * 8 + 1);
    if (!state) gt_die("out of memory");
    for (int a = 0; a < 5; a++)
        for (uint32_t i = 0; i < s->n; i++) put_le_doubles(state + ((size_t)a * m + 3 * (size_t)i) * 8, state_field(s, i, a), 3);
    uint64_t meta[M_COUNT] = {0};
    meta[M_STEP] = s->step;
    meta[M_FRAME] = r->frame_k;
    meta[M_BYTES] = bytes;
    meta[M_CRC] = crc;
    for (int k = 0; k < 4; k++) meta[M_RNG0 + k] = r->rng.s[k];
    meta[M_CSTEPS] = r->sim.c.steps;
    meta[M_CGS] = r->sim.c.grain_steps;
    meta[M_CGSC] = r->sim.c.grain_steps_in_contact;
    for (int k = 0; k < GS_NTYPES; k++) {
        meta[M_C0 + k] = r->sim.c.contacts[k];
        memcpy(&meta[M_O0 + k], &r->sim.c.max_overlap[k], 8);
    }
    unsigned char metab[M_COUNT * 8];
    put_le_u64s(metab, meta, M_COUNT);
    const char *outname = r->out_fd == 1 ? "-" : r->output;
    /* the cadence, so that a resumed run goes on checkpointing as often */
    unsigned char everyb[8];
    put_le_doubles(everyb, &r->ckpt_every, 1);
    unsigned char *flight = NULL;
    size_t flight_len = 0;
    if (r->sim.jump) {
        flight_len = FLIGHT_BYTES(s->n);
        flight = malloc(flight_len);
        if (!flight) gt_die("out of memory");
        pack_flight(flight, &r->sim);
    }
    gf_item items[5] = {{"state", state, 5 * m * 8},
                        {"meta", metab, sizeof metab},
                        {"output", outname, strlen(outname)},
                        {"checkpoint-every", everyb, sizeof everyb},
                        {"flight", flight, flight_len}};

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
    if (!rc) rc = gf_writer_put_checkpoint(cw, (double)s->step * r->sim.m.dt, s->step, items, r->sim.jump ? 5 : 4);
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

static void read_checkpoint(const char *path, checkpoint *ck)
{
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
                get_le_u64s(ck->meta, it[i].data, M_COUNT);
            } else if (!strcmp(it[i].name, "flight")) {
                ck->flight = malloc(it[i].size + 1);
                if (!ck->flight) gt_die("out of memory");
                memcpy(ck->flight, it[i].data, it[i].size);
                ck->flight_len = it[i].size;
            } else if (!strcmp(it[i].name, "output")) {
                ck->output = strndup(it[i].data, it[i].size);
            } else if (!strcmp(it[i].name, "checkpoint-every") && it[i].size == 8) {
                get_le_doubles(&ck->every, it[i].data, 1);
                ck->have_every = isfinite(ck->every) && ck->every >= 0;
            }
        }
        found = 1;
    }
    if (rc != GF_END) gt_die_reader(rd, rc);
    if (!found || !ck->state || !ck->output) gt_die("%s: not a gransim checkpoint", path);
    gf_reader_close(rd);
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
        if (r->out_fd < 0) gt_die("%s: %s", path, strerror(errno));
        gt_lock_or_die(r->out_fd, path);
        rc = gf_writer_resume(&r->w, r->out_fd, path, &r->wo, ck->meta[M_BYTES], (uint32_t)ck->meta[M_CRC]);
        if (rc == GF_ECRC || rc == GF_ETRUNC)
            gt_die("%s: does not hold the %llu bytes the checkpoint vouches for (%s): resume into a new file with -o",
                   path, (unsigned long long)ck->meta[M_BYTES], gf_strerror(rc));
    } else {
        r->out_fd = open(path, O_RDWR | O_CREAT, 0666); /* emptied once locked */
        if (r->out_fd < 0) gt_die("%s: %s", path, strerror(errno));
        gt_lock_or_die(r->out_fd, path);
        struct stat st;
        if (!fstat(r->out_fd, &st) && S_ISREG(st.st_mode) && ftruncate(r->out_fd, 0))
            gt_die("%s: %s", path, strerror(errno));
        rc = gf_writer_open(&r->w, r->out_fd, path, s, &r->wo);
        if (!rc && r->sim.s.nsub) rc = gf_writer_put_substrate(r->w, r->sim.s.nsub, r->sim.s.sub);
        /* a continuation in a new file: its frames go on from the checkpoint */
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

static void progress(const run *r, double now)
{
    const gs_model *m = &r->sim.m;
    double t = (double)r->sim.s.step * m->dt, tend = (double)r->step_end * m->dt;
    double rate = (double)(r->sim.s.step - r->step0) * m->dt / fmax(now - r->wall0, 1e-9);
    double eta = rate > 0 ? (tend - t) / rate : 0;
    fprintf(stderr, "\rgransim: t = %.3f s (%.1f%%), %.3g simulated s per wall s, ETA %d:%02d:%02d ", t,
            tend > 0 ? 100 * t / tend : 100, rate, (int)(eta / 3600), (int)fmod(eta / 60, 60), (int)fmod(eta, 60));
}

static void report_end(const run *r, double elapsed)
{
    const gs_counters *c = &r->sim.c;
    const gs_model *m = &r->sim.m;
    uint64_t steps = c->steps ? c->steps : 1;
    gt_warn("%llu steps in %.2f s wall: %.1f ns per grain-step, %.4g simulated s per wall s", (unsigned long long)c->steps,
            elapsed, 1e9 * elapsed / (double)(c->grain_steps ? c->grain_steps : 1), (double)c->steps * m->dt / fmax(elapsed, 1e-9));
    for (int k = 0; k < GS_NTYPES; k++)
        gt_warn("%-16s %.4f contacts per step, largest overlap %.3g sigma", type_name[k], (double)c->contacts[k] / (double)steps,
                c->max_overlap[k] / m->sigma);
    double gs = (double)(c->grain_steps ? c->grain_steps : 1);
    gt_warn("grain-steps with a contact: %.4f %%; searched for contacts: %.3f %%",
            100.0 * (double)c->grain_steps_in_contact / gs, 100.0 * (double)c->grain_steps_searched / gs);
    gt_warn("neighbour lists built %llu times, every %.0f steps on average; rebuilt alone: %llu pair lists, %llu scatterer lists",
            (unsigned long long)r->sim.rebuilds, (double)c->steps / (double)(r->sim.rebuilds ? r->sim.rebuilds : 1),
            (unsigned long long)r->sim.pair_refreshes, (unsigned long long)r->sim.scat_refreshes);
    if (r->sim.jump)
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
    static const char *const derived[][2] = {{"phi", "n"},          {"gamma", "amplitude"}, {"tn", "dt"},
                                             {"en", "en-scatterer"}, {"mu", "mu-sphere"},    {"mu", "mu-scatterer"},
                                             {"mu", "mu-floor"},     {"mu", "mu-ceiling"}};
    int np = 0;
    while (params[np].key) np++;
    int *user = malloc((size_t)np * sizeof *user);
    if (!user) gt_die("out of memory");
    for (int i = 0; i < np; i++) user[i] = o->given[i] > 0;
    for (int i = 0; i < np; i++) {
        const char *key = params[i].key;
        if (is_io_param(key)) continue;
        const char *v = gf_scene_get(s, key);
        if (user[i]) {
            if ((!strcmp(key, "substrate") || !strcmp(key, "init")) && (!v || strcmp(v, o->value[i])))
                gt_usage("--%s cannot change when resuming (the checkpoint has %s)", key, v ? v : "none");
            continue;
        }
        int by_default = 0;
        for (size_t d = 0; d < sizeof derived / sizeof derived[0]; d++)
            if (!strcmp(derived[d][1], key))
                for (int j = 0; j < np; j++)
                    if (user[j] && !strcmp(params[j].key, derived[d][0])) by_default = 1;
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
        const char *diff = NULL;
        if (!gf_scene_same(r.scene, ck.scene, &diff)) {
            const char *was = diff ? gf_scene_get(ck.scene, diff) : NULL, *now = diff ? gf_scene_get(r.scene, diff) : NULL;
            gt_usage("%s: the options given change '%s' from %s to %s: physics options cannot change when resuming",
                     gt_str(&o, "resume"), diff ? diff : "?", was ? was : "none", now ? now : "none");
        }
    }
    r.quiet = gt_flag(&o, "quiet");
    r.checkpoint = gt_str(&o, "checkpoint");
    r.output = gt_str(&o, "output");
    if (ckp && !gt_given(&o, "output")) r.output = ck.output;
    gs_state *s = &r.sim.s;
    alloc_state(s);
    gt_rng_seed(&r.rng, r.seed);
    if (ckp) {
        size_t m = 3 * (size_t)s->n;
        if (ck.state_len != 5 * m * 8) gt_die("%s: checkpoint state does not match %u grains", gt_str(&o, "resume"), s->n);
        for (int a = 0; a < 5; a++)
            for (uint32_t i = 0; i < s->n; i++)
                get_le_doubles(state_field(s, i, a), ck.state + ((size_t)a * m + 3 * (size_t)i) * 8, 3);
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
        r.sim.c.steps = ck.meta[M_CSTEPS];
        r.sim.c.grain_steps = ck.meta[M_CGS];
        r.sim.c.grain_steps_in_contact = ck.meta[M_CGSC];
        for (int k = 0; k < GS_NTYPES; k++) {
            r.sim.c.contacts[k] = ck.meta[M_C0 + k];
            memcpy(&r.sim.c.max_overlap[k], &ck.meta[M_O0 + k], 8);
        }
        if (r.sim.jump) {
            if (ck.flight_len != FLIGHT_BYTES(s->n))
                gt_die("%s: checkpoint has no free-flight state for %u grains", gt_str(&o, "resume"), s->n);
            if (unpack_flight(&r.sim, ck.flight))
                gt_die("%s: checkpoint's free-flight state is inconsistent", gt_str(&o, "resume"));
            if (gs_sim_restore_lists(&r.sim)) gt_die("out of memory");
            gs_jump_restore(&r.sim);
        } else if (gs_sim_build_lists(&r.sim)) {
            gt_die("out of memory");
        }
    } else if (gs_sim_prime(&r.sim)) {
        gt_die("out of memory");
    }
    signal(SIGPIPE, SIG_IGN);
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    open_output(&r, argc, argv, ckp);
    if (!r.quiet) report_start(&r);
    int tty = isatty(2) && !r.quiet;
    r.wall0 = wall();
    r.step0 = s->step;
    double last_progress = r.wall0;
    uint64_t next_frame = r.frame_k < r.nframes ? frame_step(&r, r.frame_k) : UINT64_MAX;
    while (next_frame == s->step && r.frame_k < r.nframes) {
        write_frame(&r);
        next_frame = r.frame_k < r.nframes ? frame_step(&r, r.frame_k) : UINT64_MAX;
    }
    while (s->step < r.step_end) {
        if (gs_sim_step(&r.sim)) fail_report(&r);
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
        if (tty && (s->step & 4095) == 0) {
            double now = wall();
            if (now - last_progress > 0.5) {
                progress(&r, now);
                last_progress = now;
            }
        }
    }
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

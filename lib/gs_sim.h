/* gs_sim.h -- one simulation: model, state, neighbour structures, counters,
 * and the step.
 *
 * The step is velocity Verlet with a velocity predictor (doc/model.md
 * "Integration"), as the paper uses, because the force depends on velocity:
 *   x(t+dt) = x + v dt + a dt^2/2
 *   v*      = v + a dt,  w* = w + alpha dt
 *   a(t+dt) = F(x(t+dt), v*, w*) / m,  alpha(t+dt) = T / I
 *   v(t+dt) = v + (a + a(t+dt)) dt/2, the same for w.
 * Time is step * dt, computed from the integer step, so the plates' phase
 * never drifts and a resumed run sees exactly the same times.
 */
#ifndef GS_SIM_H
#define GS_SIM_H

#include <stddef.h>

#include "gs_model.h"

/* Counters for the summary (and, later, the work the skipping saves). */
typedef struct {
    uint64_t steps;
    uint64_t contacts[GS_NTYPES];       /* contact-steps by type */
    double max_overlap[GS_NTYPES];      /* largest xi seen, cm */
    uint64_t grain_steps_in_contact;    /* grain-steps with any contact */
    uint64_t grain_steps;
    uint64_t grain_steps_searched;      /* grain-steps whose contacts were searched */
    uint64_t sleeps;                    /* certificates that put a grain to sleep (jump) */
} gs_counters;

/* What stopped a step. */
typedef struct {
    int code;           /* GS_OK, GS_EOVERLAP, GS_ENAN */
    uint64_t step;
    uint32_t i, j;      /* grains (j: other grain or scatterer index) */
    int type;           /* contact type */
    double overlap;     /* cm */
} gs_failure;

enum { GS_OK = 0, GS_EOVERLAP = 1, GS_ENAN = 2, GS_ENOMEM = 3, GS_ECHECKPOINT = 4 };

/* Neighbour lists with a skin (Verlet lists), in the horizontal plane: the
 * plates confine the grains to a layer, so only x and y decide who can meet.
 * Lists are rebuilt when some grain has moved more than skin/2 since the last
 * build (the jump integrator rebuilds that grain's alone: gs_lists.c).  Each
 * entry carries the periodic image offset fixed at build time, so the step
 * never wraps coordinates, and lists are sorted by index so that forces are
 * summed in an order that does not depend on when the lists were built: a
 * resumed run adds exactly the same numbers in the same order. */
typedef struct {
    uint32_t j;
    double ox, oy; /* d = r_i - r_j - (ox, oy) is the minimum image */
} gs_pair_entry;

typedef struct {
    uint32_t k;
    double x, y;   /* scatterer centre in grain i's unwrapped frame */
} gs_scat_entry;

/* Steps per block of the floor's motion (gs_drive.c): one sine and cosine
 * per block, a table of 16 B a step. */
#define GS_DRIVE_BLOCK 256

/* List skins, in units of sigma.  The step integrators (plain, skip) look
 * at every listed candidate of every grain each step: a thin skin.  The jump
 * integrator looks only at awake grains and refreshes each grain's lists
 * on its own, but a refresh wakes the sleepers it adds as neighbours and a
 * sleeper may not stray skin/2: a thick skin for pairs (few at these
 * densities), and a thin one for scatterers. */
#define GS_SKIN_STEP 0.1
#define GS_SKIN_JUMP 0.2
#define GS_SKIN_SCAT_JUMP 0.03

/* What the lists and the jump integrator keep of each grain, side by side
 * in one cache line: an awake grain reads most of it every step. */
typedef struct {
    double ref[2];               /* horizontal position where its pair list was made */
    double sref[2];              /* ... and its scatterer list */
    uint64_t wake, anchor;       /* jump: asleep until step wake (0: awake), in free flight from anchor */
    uint32_t scat_count, nb_count; /* the lengths of its lists */
    unsigned char touched;       /* this step */
    unsigned char unbounded;     /* ... by a contact that may give it energy: another grain, or a
                                  * plate under GS_PLATE_CENTRE (no bound on its speed holds) */
    unsigned char relies;        /* jump: its certificate assumed its free neighbours stay free */
    unsigned char mark;          /* scratch for one pass (busy, kept awake) */
} gs_grain;

/* A grain's step-internal vectors side by side (two cache lines): the
 * predicted velocity and spin the contact law reads, and the force and
 * torque it sums, which the correction reads. */
typedef struct {
    double vstar[3], wstar[3]; /* v + a dt, w + alpha dt */
    double force[3], torque[3];
} gs_work;

/* The integrators (gransim(1), --integrator): plain steps and searches
 * every grain; skip leaves out the searches of grains certified free (the
 * same bits); jump advances those in closed form (gs_jump.c; equal up to
 * rounding). */
typedef enum { GS_PLAIN = 0, GS_SKIP = 1, GS_JUMP = 2 } gs_integrator;

typedef struct {
    gs_model m;
    gs_state s;
    gs_integrator integrator;
    gs_counters c;
    gs_failure fail;
    double max_overlap_frac; /* stop when xi > this * sigma */
    double skin;             /* pair lists, cm; 0 means the default */
    double skin_scat;        /* scatterer lists, cm; 0 means the default */
    /* work arrays */
    gs_work *wk;                            /* n */
    gs_grain *g;                            /* n */
    double *eel;                            /* elastic energy of a touched grain's plate and scatterer contacts */
    /* Grains whose accelerations may differ from free flight's (0, 0, -g) and
     * zero spin acceleration: touched this step or the one before.  Every
     * other grain has zero force and torque, a = (0, 0, -g), alpha = 0 and
     * w* = w, so its correct step is v_z alone and its spin needs nothing. */
    uint32_t *tlist, ntouched;              /* touched this step */
    uint32_t *busy, nbusy;                  /* touched this step or the previous */
    uint32_t *prev_tlist, nprev;
    int all_busy;                           /* the next step treats every grain as busy */
    /* neighbour lists */
    uint64_t scat_refreshes;      /* scatterer lists rebuilt one by one */
    gs_pair_entry *nb;            /* n * nb_cap: each grain's neighbours, sorted by j (gs_lists.c) */
    uint32_t nb_cap;
    gs_pair_entry *nb_scratch;    /* 2 nb_cap, for gs_pair_refresh */
    uint32_t *nb_added;           /* n: the neighbours gs_pair_refresh added */
    uint64_t pair_refreshes;      /* pair lists rebuilt one by one */
    gs_scat_entry *scat;          /* n * scat_cap */
    uint32_t scat_cap;
    uint64_t rebuilds;
    /* free-flight skipping (gs_freeflight.c): grain i provably touches
     * nothing before step next_search[i], so its contact search is skipped
     * until then (0: search every step); its motion is still integrated every
     * step, so results are bit-identical to searching everything */
    uint64_t *next_search;
    /* free flight in closed form (gs_jump.c): a grain certified free is put
     * to sleep.  Its pos and vel then hold its state at step g[i].anchor
     * (acc is (0, 0, -g), alpha 0, omega constant) and it is not stepped
     * until step g[i].wake, when its state is computed from the anchor
     * exactly (gs_flight) and it is stepped again; g[i].wake = 0 means awake.
     * The awake grains are act[0..nact).  Sleepers wait in a heap by wake
     * step. */
    uint32_t *act, nact;          /* in no particular order */
    uint64_t *cpair_key;          /* this step's touching pairs: i << 32 | place in i's list */
    size_t cpair_cap;
    uint32_t *heap, nheap;
    uint32_t *hpos;               /* hpos[i]: i's place in heap, UINT32_MAX if none; apart from g,
                                   * since sifting writes it for grains the step does not read */
    uint64_t *hkey;               /* wake step of heap[p] */
    /* wall_free[i]: the last step up to which grain i's present free flight
     * provably meets no plate or scatterer (its last wall certificate), 0
     * when none holds: a contact ends the flight and clears it.  A grain
     * re-certified within the same flight (woken by a neighbour, or by a
     * certificate its neighbours cut short) takes its wall bound from here
     * instead of computing it again (gs_jump.c) */
    uint64_t *wall_free;
    double *view_pos, *view_vel, *view_omega; /* gs_sim_view's output, 3 n each */
    /* the floor's motion (gs_drive.c): cos and sin of w dt b for b <
     * GS_DRIVE_BLOCK, side by side, and of w dt B a for the block a last
     * asked for */
    double *drive_tab;
    uint64_t drive_block;
    double drive_cos, drive_sin;
    /* cell grid over ref, for finding neighbours */
    int nc;                       /* cells per side, 0 = all pairs */
    double cell;
    uint32_t *cell_head;          /* nc * nc: first grain, UINT32_MAX if none */
    uint32_t *cell_next, *cell_prev, *cell_of; /* n: a doubly linked list per cell */
    /* scatterer grid (fixed, floor frame) */
    int ns;
    double scell;
    uint32_t *sgrid_start;        /* ns*ns + 1 */
    gs_scat_entry *sgrid;         /* nsub: index and centre, sorted by cell (read in sequence) */
} gs_sim;

/* Allocate work arrays and build the scatterer grid for s->s (n, nsub and
 * their arrays set, model derived).  0 on success, -1 out of memory. */
int gs_sim_init(gs_sim *s);
void gs_sim_free(gs_sim *s);
/* Neighbour lists and accelerations at the current state (call once before
 * the first step, and after changing the state by hand).  0, or -1 when out
 * of memory. */
int gs_sim_prime(gs_sim *s);
/* One step.  GS_OK, or a failure described in s->fail. */
int gs_sim_step(gs_sim *s);
/* Positions, velocities and (omega not NULL) spins of every grain at the
 * current step, sleepers included, as arrays of 3 n.  They stay valid until
 * the next step or call. */
void gs_sim_view(gs_sim *s, const double **pos, const double **vel, const double **omega);
/* ---- checkpoints (gs_checkpoint.c) -------------------------------------------
 * A tool keeps the simulator in three items of its checkpoint, whatever it
 * keeps of its own besides: the state (gs_state_bytes(n) bytes: pos, vel,
 * omega, acc, alpha, each 3 n little-endian doubles), the counters
 * (GS_COUNTER_WORDS u64: steps, grain-steps, in contact, contacts and
 * largest overlaps by type) and, for the jump integrator, its free flights
 * (gs_flight_bytes).  To resume: set n, allocate the state, unpack it, set
 * the step, gs_sim_init, unpack the counters, then gs_sim_resume with the
 * flight item.  The layouts do not change between versions. */
size_t gs_state_bytes(uint32_t n);
void gs_state_pack(const gs_state *s, unsigned char *p);
void gs_state_unpack(gs_state *s, const unsigned char *p);
#define GS_COUNTER_WORDS (3 + 2 * GS_NTYPES)
void gs_counters_pack(const gs_counters *c, uint64_t v[GS_COUNTER_WORDS]);
void gs_counters_unpack(gs_counters *c, const uint64_t v[GS_COUNTER_WORDS]);
size_t gs_flight_bytes(const gs_sim *s);
void gs_flight_pack(const gs_sim *s, unsigned char *p);
/* After gs_sim_init of an unpacked state: the lists as they were and, for
 * the jump integrator, its free flights from the flight item (its bytes and
 * length).  GS_OK; GS_ENOMEM; GS_ECHECKPOINT when the item does not fit
 * this run (length, or a wake step not after the checkpoint's step). */
int gs_sim_resume(gs_sim *s, const unsigned char *flight, size_t len);
/* Little-endian u64 and double arrays, as the items hold them. */
void gs_le_put_u64(unsigned char *p, const uint64_t *v, size_t n);
void gs_le_get_u64(uint64_t *v, const unsigned char *p, size_t n);
void gs_le_put_double(unsigned char *p, const double *v, size_t n);
void gs_le_get_double(double *v, const unsigned char *p, size_t n);


#endif

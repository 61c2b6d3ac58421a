/* gs_model.h -- the model of doc/model.md as data: parameters, the contact
 * constants derived from them, and the state of the grains.
 *
 * Everything the simulator computes with lives in two structs: gs_model
 * (constant during a run) and gs_state (what a step changes).  State arrays
 * are flat, 3 doubles per grain (x0 y0 z0 x1 ...), laid out like the frame
 * arrays of gframe(5), so writing a frame is a copy and a compress.
 * Units: cm, g, s.  Names start with gs_ (the simulator's part of lib/).
 */
#ifndef GS_MODEL_H
#define GS_MODEL_H

#include <stdint.h>

/* The paper's values (Perera-Burgos et al., section "Simulation"). */
#define GS_PAPER_L 16.0          /* box side, cm */
#define GS_PAPER_SIGMA 0.44      /* grain diameter sigma_s, cm */
#define GS_PAPER_SIGMA_HS 0.2    /* scatterer diameter sigma_hs, cm */
#define GS_PAPER_DENSITY 7.8     /* steel, g/cm^3 (trajectories do not depend on it) */
#define GS_PAPER_FREQ 60.0       /* drive frequency f, Hz */
#define GS_PAPER_GAMMA 3.5       /* Gamma = (2 pi f)^2 A / g, for A = 0.024 cm */
#define GS_PAPER_TN 7.1e-5       /* collision time t_n, s */
#define GS_PAPER_EN 0.36         /* sphere-sphere and sphere-scatterer e_n (also 0.66, 1) */
#define GS_PAPER_EN_PLATE 0.878  /* sphere-plate e_n, steel on acrylic */
#define GS_PAPER_MU 0.25         /* dynamic Coulomb friction, every surface */
#define GS_PAPER_PHI 0.15        /* packing fraction (0.15 ... 0.35) */
#define GS_PAPER_DT_PER_TN 100.0 /* dt = t_n / 100 */
#define GS_GRAVITY 981.0         /* cm/s^2 */
#define GS_PI 3.14159265358979323846
/* The largest dt found to keep T_g, D and g(r) at contact within statistical
 * error of a t_n/400 run (make bench, work-precision table): t_n/20. */
#define GS_DT_ACCURATE_DIV 20.0
/* The largest unwrapped horizontal coordinate accepted in an initial
 * state, cm: far beyond any trajectory of the study (50 s at 100 cm/s is
 * 5000 cm), and where ulp(x) = 1.9e-9 cm is still below a step's motion at
 * 0.01 cm/s (7e-9 cm); at 1e12 cm a grain at 10 cm/s would stand still. */
#define GS_MAX_UNWRAPPED 1e7
/* Plate separation h = 1.6 sigma_s + sigma_hs / 4 (section "Simulation"). */
#define GS_PAPER_GAP (1.6 * GS_PAPER_SIGMA + GS_PAPER_SIGMA_HS / 4)

/* Contact types: each has its own e_n, mu and effective mass. */
enum { GS_SPHERE = 0, GS_SCATTERER = 1, GS_FLOOR = 2, GS_CEILING = 3, GS_NTYPES = 4 };

/* The regularised friction's gain: the fraction of the sliding velocity the
 * capped force may remove in one step (gs_contact.h says why 0.1). */
#define GS_FRICTION_C 0.1

/* How Coulomb friction treats v_t -> 0 (see gransim(1)). */
enum {
    GS_FRICTION_CAPPED = 0, /* |F_t| <= c m_t |v_t| / dt: slip relaxes over ~1/c steps */
    GS_FRICTION_PURE = 1    /* F_t = -mu |F_n| v_t/|v_t| always: chatters at v_t ~ 0 */
};

/* Which velocity the floor's and the ceiling's friction acts on (see
 * doc/model.md, "Plate friction: two readings").  The torque is (-R n) x F_t
 * under both. */
enum {
    GS_PLATE_CONTACT = 0, /* the contact point's, v - R w x n: rigid-body mechanics (default) */
    GS_PLATE_CENTRE = 1   /* the grain's centre, v: what the paper's figures follow; not energy-consistent */
};

typedef struct {
    /* parameters, as given */
    double L, sigma, density, gap, freq, amplitude, gravity, tn, dt;
    double en[GS_NTYPES];   /* e_n used to set gamma (nominal, the paper's mapping) */
    double mu[GS_NTYPES];
    double sigma_hs;        /* scatterer diameter */
    int friction;
    int plate_friction;     /* GS_PLATE_CONTACT or GS_PLATE_CENTRE */
    /* derived */
    double radius, mass, inertia;      /* R = sigma/2, m, I = m sigma^2 / 10 */
    double meff[GS_NTYPES];            /* m/2 sphere-sphere, m otherwise */
    double mt[GS_NTYPES];              /* tangential effective mass (friction cap) */
    double slip_gain[GS_NTYPES];       /* the cap's |F_t| / |v_t|: GS_FRICTION_C m_t / dt */
    double kappa[GS_NTYPES], gamma[GS_NTYPES];
    double w;                          /* drive angular frequency 2 pi f */
    double rc_scat;                    /* contact distance sphere-scatterer */
    int any_friction;                  /* some mu > 0: rotation matters */
} gs_model;

/* Fill the derived constants from the parameters: kappa = m_eff (pi^2 +
 * ln^2 e_n) / t_n^2, gamma = -2 m_eff ln(e_n) / t_n (doc/model.md "Contacts"). */
void gs_model_derive(gs_model *m);

/* Largest stable time step of the step (gs_sim.h) for contact type k: the
 * linear map of (x, v, a) that velocity Verlet with the velocity predictor v*
 * = v + a dt makes of a damped oscillator has spectral radius 1 at
 * (2/w0)(sqrt(1+4z^2) - 2z), w0 = sqrt(kappa/m_eff), z = gamma / (2
 * sqrt(kappa m_eff)).  (The central-difference limit (2/w0)(sqrt(1+z^2) - z)
 * is larger: the predictor damps with a velocity half a step late.) */
double gs_dt_limit(const gs_model *m, int k);

/* Plate (floor) height at time t: A sin(w t).  The step takes it and the
 * floor's speed from gs_drive (gs_step.h), a function of the step. */
double gs_floor_z(const gs_model *m, double t);

/* The clamped linear spring-dashpot, solved exactly (Schwager and Poeschel,
 * Granular Matter 9, 465, 2007): for a contact of collision time tn and
 * nominal restitution en, the restitution really produced and the duration
 * of the contact (until the force, clamped to be repulsive, first vanishes).
 * Independent of the effective mass. */
void gs_clamped_restitution(double tn, double en, double *e_real, double *duration);
/* The nominal en for which the clamped model gives e_real; -1 if e_real is
 * not reachable (it must lie in (e_min, 1], e_min about 0.135... see
 * gransim(1)). */
double gs_nominal_for_real(double tn, double e_real);

/* One grain's state in two records: a step reads each whole for each grain
 * it moves (two lines or three, where five arrays took up to ten).  The
 * spin is apart because only grains near a contact need it each step. */
typedef struct {
    double pos[3], vel[3]; /* position unwrapped */
    double acc[3];         /* acceleration at the current time */
} gs_body;
typedef struct {
    double omega[3], alpha[3]; /* spin, and its acceleration at the current time */
} gs_spin;

typedef struct {
    uint32_t n;
    gs_body *b;                 /* n */
    gs_spin *w;                 /* n */
    uint64_t step;              /* time = step * dt */
    uint32_t nsub;
    double *sub;                /* 2 nsub scatterer centres, floor frame */
} gs_state;

#endif

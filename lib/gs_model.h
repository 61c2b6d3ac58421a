/* gs_model.h -- the model of doc/model.md as data: parameters, the contact
 * constants derived from them (by the law, gs_law.h), and the state of the
 * grains.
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
 * capped force may remove in one step (gs_law.h says why 0.1). */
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
    double mu_roll[GS_NTYPES]; /* rolling resistance coefficient (gs_law.h gs_rolling), 0: none */
    double sigma_hs;        /* scatterer diameter */
    int friction;
    int plate_friction;     /* GS_PLATE_CONTACT or GS_PLATE_CENTRE */
    /* derived */
    double radius, mass, inertia;      /* R = sigma/2, m, I = m sigma^2 / 10 */
    double meff[GS_NTYPES];            /* m/2 sphere-sphere, m otherwise */
    double mt[GS_NTYPES];              /* tangential effective mass (friction cap) */
    double slip_gain[GS_NTYPES];       /* the cap's |F_t| / |v_t|: GS_FRICTION_C m_t / dt */
    double kappa[GS_NTYPES], gamma[GS_NTYPES];
    double roll_radius[GS_NTYPES];     /* rolling radius R_i R_j / (R_i + R_j): R/2, R r_hs/(R + r_hs), R */
    double roll_gain[GS_NTYPES];       /* the rolling cap's |M_r| / |w_r|: GS_FRICTION_C I_r / dt */
    double w;                          /* drive angular frequency 2 pi f */
    double rc_scat;                    /* contact distance sphere-scatterer */
    int any_friction;                  /* some mu or mu_roll > 0: rotation matters */
    int any_rolling;                   /* some mu_roll > 0 */
} gs_model;





/* Fill the derived constants from the parameters: the masses, the drive's
 * angular frequency, and each contact type's constants from the law
 * (gs_law.h). */
void gs_model_derive(gs_model *m);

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

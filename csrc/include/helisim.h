/*
 * helisim.h - public C ABI of the helisim flight-dynamics core.
 *
 * Model of: "A Flight Dynamics Model for a Small-Scale Flybarless Helicopter"
 * (the paper in shared/spec/paper.txt). Equation numbers below refer to it.
 *
 * Conventions
 *  - SI units and radians everywhere; double precision.
 *  - Body axes x forward, y right, z down; F_o is north-east-down, so the
 *    state x_Z and the velocity V_Z = d(x_Z)/dt are positive DOWN.
 *  - Every fallible function returns an int status (HS_OK on success) that
 *    hs_strerror() explains.
 *  - An hs_model_t is immutable after hs_model_create(): it may be shared by
 *    any number of threads.  hs_derivative() and hs_step() neither allocate
 *    nor touch global state; the caller owns states and inputs.
 */
#ifndef HELISIM_H
#define HELISIM_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HS_VERSION_MAJOR 0
#define HS_VERSION_MINOR 1
#define HS_VERSION_PATCH 0

/* ------------------------------------------------------------------ status */
enum hs_status {
    HS_OK = 0,
    HS_EINVAL = 1,      /* invalid argument: NULL pointer, bad size or count, a value
                           outside its documented range, an uninitialised object */
    HS_EPARAM = 2,      /* a model parameter or model option breaks its rule */
    HS_ENONFINITE = 3,  /* NaN or Inf in a value the caller passed in (argument,
                           state or input); computed values give HS_EDIVERGED */
    HS_ESINGULAR = 4,   /* a linear system is singular (exactly, or its solution
                           is not finite) */
    HS_ENOCONV = 5,     /* an iteration did not converge */
    HS_ENOMEM = 6,      /* allocation failed (model creation only) */
    HS_ELAPACK = 7,     /* LAPACKE reported an illegal argument (an internal error) */
    HS_EENVELOPE = 8,   /* the state left the model's envelope (hs_envelope_t) */
    HS_ECRASHED = 9,    /* touchdown faster than params.crash_speed (ground contact on) */
    HS_EINTERRUPTED = 10, /* the caller's interrupt callback asked to stop (hs_interrupt_fn) */
    HS_EDIVERGED = 11,  /* a computed value became NaN or Inf from finite inputs:
                           the state diverged or a result overflowed */
    HS_EDOMAIN = 12     /* a state outside the domain of the equations: rotor speed
                           Omega < 0, or the Euler-angle singularity |theta| = 90 deg */
};

/* Interrupt callback of the long calls (hs_periodic_average, hs_trim): polled
 * once per rotor revolution of work; a nonzero return stops the call with
 * HS_EINTERRUPTED.  A binding implements it with its own signal check (the
 * Python binding: PyErr_CheckSignals under the GIL).  NULL: never polled.
 * hs_step is not polled: a caller wanting to interrupt steps in chunks. */
typedef int (*hs_interrupt_fn)(void *ctx);

/* Human-readable explanation of a status code (never NULL, static storage). */
const char *hs_strerror(int status);

/* ------------------------------------------------------------- state layout
 * The state is a flat double[] of hs_model_nx(model) = HS_NX(N_b) entries.
 * Fixed-position block first, so indices never depend on the blade count;
 * the per-blade block of blade k (k = 0..N_b-1) starts at HS_X_BLADE0 + 4 k.
 */
enum hs_state_index {
    HS_X_N = 0,         /* north position of the CG in F_o [m] (Eq. 1) */
    HS_X_E,             /* east position [m] */
    HS_X_Z,             /* down position [m] (altitude = -x_Z) */
    HS_U,               /* body-axis velocity components [m/s] (Eq. 2) */
    HS_V,
    HS_W,
    HS_PHI,             /* Euler angles: roll, pitch, yaw [rad] (Eq. 4) */
    HS_THETA,
    HS_PSI,
    HS_P,               /* body angular rates [rad/s] (Eq. 3) */
    HS_Q,
    HS_R,
    HS_LAMBDA_0,        /* Pitt-Peters inflow states [-] (Eq. 62) */
    HS_LAMBDA_S,
    HS_LAMBDA_C,
    HS_OMEGA,           /* main-rotor speed [rad/s] (Eq. 70) */
    HS_PSI_ROTOR,       /* main-rotor azimuth of blade 0 [rad] */
    HS_P_SHAFT,         /* engine shaft power [W] (Eq. 71) */
    HS_ACT_THETA_0,     /* actuator positions [rad] (Table 1 limits) */
    HS_ACT_THETA_1C,
    HS_ACT_THETA_1S,
    HS_ACT_THETA_TR,
    HS_X_BLADE0         /* first per-blade state */
};

/* Offsets inside one blade's block. */
enum hs_blade_index {
    HS_BL_BETA = 0,     /* flap angle [rad] */
    HS_BL_ZETA,         /* lag angle [rad] */
    HS_BL_BETA_DOT,     /* flap rate [rad/s] */
    HS_BL_ZETA_DOT,     /* lag rate [rad/s] */
    HS_BL_NSTATE
};

#define HS_MAX_BLADES 8
#define HS_NX(nb) (HS_X_BLADE0 + HS_BL_NSTATE * (nb))
#define HS_NX_MAX HS_NX(HS_MAX_BLADES)

/* Control vector (Eq. 23, Eq. 74). */
enum hs_control_index {
    HS_THETA_0 = 0,     /* main-rotor collective [rad] */
    HS_THETA_1C,        /* main-rotor lateral cyclic [rad] */
    HS_THETA_1S,        /* main-rotor longitudinal cyclic [rad] */
    HS_THETA_TR,        /* tail-rotor collective [rad] */
    HS_NU
};

/* Everything that drives the model from outside, besides the state. */
typedef struct hs_input {
    double controls[HS_NU];  /* commanded controls [rad] */
    double wind_E[3];        /* wind velocity (u_w, v_w, w_w) in F_E [m/s] (Eq. 51, 81) */
    double force_b[3];       /* external force at the CG in body axes [N] */
    double moment_b[3];      /* external moment about the CG in body axes [N m] */
    int engine_failed;       /* nonzero: the engine has failed (Eq. 71 decay, any mode) */
} hs_input_t;

/* ---------------------------------------------------------------- parameters
 * Table 1 of the paper, SI units.  hs_params_trex() fills the built-in
 * Align T-REX values.  Inertia products follow Etkin: the inertia matrix is
 * [[A, -F, -E], [-F, B, -D], [-E, -D, C]] with E = int(x z dm) etc.
 */
typedef struct hs_params {
    /* environment */
    double rho;              /* air density [kg/m^3] */
    double T_static;         /* static temperature [K] */
    double gamma_air;        /* specific heat ratio of air [-] */
    double R_air;            /* gas constant of air [J/(kg K)] */
    double g;                /* gravitational acceleration [m/s^2] */
    double mu_air;           /* dynamic viscosity of air [Pa s] (not in Table 1; for Re) */
    /* vehicle */
    double mass;             /* total mass m_V [kg] */
    double I_xx;             /* A [kg m^2] */
    double I_yy;             /* B [kg m^2] */
    double I_zz;             /* C [kg m^2] */
    double I_yz;             /* D [kg m^2] */
    double I_xz;             /* E [kg m^2] */
    double I_xy;             /* F [kg m^2] */
    double x_fus, y_fus, z_fus;  /* fuselage aerodynamic centre wrt CG, body axes [m] */
    /* actuators: position limits [rad] and rate limits [rad/s] */
    double theta_0_min, theta_0_max;
    double theta_1c_min, theta_1c_max;
    double theta_1s_min, theta_1s_max;
    double theta_TR_min, theta_TR_max;
    double theta_0_rate_max, theta_1c_rate_max, theta_1s_rate_max, theta_TR_rate_max;
    double actuator_bandwidth;  /* servo bandwidth [rad/s] (not in Table 1) */
    /* main rotor */
    int Gamma;               /* rotation direction: +1 CCW, -1 CW (seen from above) */
    int N_b;                 /* number of blades, 1..HS_MAX_BLADES */
    double Omega_nom;        /* nominal rotor speed Omega_MR100% [rad/s] */
    double R_rot;            /* rotor radius from the hub centre [m] */
    double M_bl;             /* blade mass outboard of the flap hinge [kg] */
    double K_S_beta;         /* flap hinge spring [N m/rad] */
    double K_D_beta;         /* flap hinge damper [N m s/rad] */
    double K_S_zeta;         /* lag hinge spring [N m/rad] */
    double K_D_zeta;         /* lag hinge damper [N m s/rad] */
    double e_P;              /* hub centre to pitch hinge [m] */
    double e_L;              /* pitch hinge to lag hinge [m] */
    double e_F;              /* lag hinge to flap hinge [m] */
    double r_c;              /* root cut-out from the flap hinge [m] */
    double c_bl;             /* blade chord [m] */
    double theta_wash;       /* blade twist at the tip [rad] */
    double y_G_bl;           /* blade CG from the flap hinge [m] */
    double psi_PA;           /* swashplate phase angle [rad] */
    double beta_P;           /* precone [rad] */
    double K_theta_beta;     /* pitch-flap coupling ratio [-] */
    double K_theta_zeta;     /* pitch-lag coupling ratio [-] */
    double B_tip;            /* tip-loss factor B [-] */
    double x_H, y_H, z_H;    /* hub position wrt CG, body axes [m] */
    /* tail rotor */
    int N_b_TR;              /* number of tail-rotor blades */
    double Omega_TR_nom;     /* nominal tail-rotor speed [rad/s] */
    double R_TR;             /* tail-rotor radius [m] */
    double delta3_TR;        /* hinge skew angle for pitch-flap coupling [rad] */
    double theta_bias_TR;    /* preset collective pitch bias [rad] */
    double dbeta0_dT_TR;     /* partial coning angle wrt thrust [rad/N] */
    double b_t1;             /* tail blockage constant [-] */
    double v_bl;             /* blockage transition velocity [m/s] */
    double c_TR;             /* tail-rotor blade chord [m] */
    double B_TR;             /* tail-rotor tip-loss factor [-] */
    double cl_alpha_TR;      /* tail-rotor lift-curve slope [1/rad] */
    double CD_TR;            /* tail-rotor mean profile-drag coefficient [-] */
    double x_TR, y_TR, z_TR; /* tail-rotor hub wrt CG, body axes [m] */
    /* engine (not in Table 1, except tau_p which the paper leaves to identify) */
    double P_max;            /* maximum shaft power of the power-limited governor [W] */
    double tau_p;            /* shaft-power decay time constant after a failure [s] (Eq. 71) */
    double tau_engine;       /* engine power response time constant [s] */
    double k_gov;            /* governor gain [1/s] */
    /* fuselage (Section 5): reference quantities of the coefficient tables;
     * defaults: the Bo-105's (7.5 m^2, 8.56 m) scaled by 0.9 / 4.91 */
    double S_ref_fus;        /* reference area [m^2] */
    double L_ref_fus;        /* reference length [m] */
    /* horizontal and vertical tails (Section 6; not in Table 1): flat plates.
     * Areas 0 by default, as the paper's FLIGHTLAB comparison (no tails). */
    double S_HT, x_HT, y_HT, z_HT, cl_alpha_HT;   /* [m^2], [m], [1/rad] */
    double S_VT, x_VT, y_VT, z_VT, cl_alpha_VT;
    double cd0_tail, cd90_tail;                   /* flat-plate drag at 0 and 90 deg [-] */
    /* skid ground contact (not in the paper): four skid ends at
     * (x_front | x_rear, +-y, z) wrt the CG, body axes */
    double skid_x_front, skid_x_rear, skid_y, skid_z;  /* [m] */
    double k_skid, c_skid;   /* vertical stiffness [N/m] and damping [N s/m] per skid end */
    double mu_skid;          /* Coulomb friction coefficient [-] */
    double v_slip_skid;      /* friction regularisation velocity [m/s] */
    double crash_speed;      /* touchdown sink rate flagged as a crash [m/s] */
    /* rotor-body coupling (issue 9) */
    int tail_rotor_drive;    /* 1: a free (engine-off or power-limited) main rotor also drives the
                                tail rotor through the gearbox (its power loads the rotor-speed
                                equation); 0: the paper's Eq. 72, main-rotor power only */
    double I_hub;            /* inertia about the shaft of the parts that turn with the rotor
                                inboard of the blades (hub, grips, main gear, the tail drive
                                referred to the main shaft) [kg m^2]; 0 in the paper (Section
                                3.1, assumption 3) */
    /* geometry the T-REX does not need (0 there; the Bo-105 preset sets them) */
    double gamma_s;          /* forward shaft tilt: the hub axes F_HB are body axes turned
                              * nose-down by gamma_s about y_b [rad] */
    double i_HT;             /* horizontal-tail incidence, leading edge up [rad] */
    double i_VT;             /* vertical-tail incidence, positive: side force to starboard
                              * in forward flight at zero sideslip [rad] */
    double cant_TR;          /* tail-rotor cant about x_b, positive: thrust tilted up; the
                              * thrust axis is (0, Gamma cos, -sin) [rad] */
} hs_params_t;

/* Constants derived from the parameters once, at model creation. */
typedef struct hs_derived {
    double Delta_e;          /* e_P + e_L + e_F: hub centre to flap hinge [m] */
    double R_bl;             /* R_rot - Delta_e: blade radius from the flap hinge [m] */
    double C0;               /* first mass moment M_bl y_G about the flap hinge [kg m] (Eq. 37) */
    double I_beta;           /* M_bl R_bl^2 / 3: inertia about the flap hinge [kg m^2] (Eq. 37) */
    double I_b;              /* blade inertia about the shaft [kg m^2] (Eq. 70) */
    double gear_ratio;       /* Omega_TR_nom / Omega_nom [-] */
    double sigma;            /* main-rotor solidity N_b c_bl / (pi R_rot) [-] */
    double sigma_TR;         /* tail-rotor solidity [-] */
    double speed_of_sound;   /* sqrt(gamma R T) [m/s] */
    double inertia[9];       /* vehicle inertia matrix, row-major [kg m^2] */
    double inertia_inv[9];   /* its inverse, row-major [1/(kg m^2)] */
    double dt_default;       /* 1/24 of a rotor revolution at Omega_nom [s], or 1/(24 k)
                                when the free rotor's hub-lag mode needs it (params.c) */
    int nx;                  /* state dimension HS_NX(N_b) */
    /* the vehicle without its blades (Table 1 gives the whole vehicle: the blades'
     * share at zero flap, lag and pitch, averaged over the rotor azimuth, removed);
     * reference point O = the vehicle CG with the blades at zero flap and lag */
    double mass_body;        /* m - N_b M_bl [kg] */
    double c_body[3];        /* CG of the body without blades wrt O, body axes [m] */
    double inertia_body[9];  /* its inertia about O, row-major [kg m^2] */
    double lambda_hub_lag;   /* the free rotor's hub-lag mode, -N_b K_D_zeta / inertia [1/s]
                                (params.c; sets dt_default) */
} hs_derived_t;

/* Fill p with the built-in Align T-REX values of Table 1. */
int hs_params_trex(hs_params_t *p);

/* Check every rule; on failure return HS_EPARAM and, when msg != NULL,
 * write a message naming the parameter and the rule (NUL-terminated). */
int hs_params_validate(const hs_params_t *p, char *msg, size_t msglen);

/* Parameter introspection, for bindings and files: one entry per field. */
enum hs_param_kind { HS_PARAM_DOUBLE = 0, HS_PARAM_INT = 1 };
typedef struct hs_param_info {
    const char *name;        /* field name, as in hs_params_t */
    const char *unit;        /* SI unit, "-" for none */
    const char *group;       /* environment, vehicle, actuators, main_rotor, tail_rotor */
    const char *doc;         /* one-line description (with the paper's symbol) */
    int kind;                /* enum hs_param_kind */
    size_t offset;           /* offsetof(hs_params_t, name) */
} hs_param_info_t;

int hs_param_count(void);
const hs_param_info_t *hs_param_info(int i);   /* NULL when out of range */

/* ------------------------------------------------------------ airfoil tables
 * Section lift, drag and pitching-moment coefficients over the full circle of
 * angle of attack and against the chord Reynolds number (paper Eqs. 52-53).
 * Grid: alpha_k = alpha0 + k dalpha, k = 0..n_alpha-1, uniform, covering
 * [-pi, pi] with both ends present (equal values there).  Row r of cl, cd,
 * cm holds Re = re[r]; element (r, k) is at index r * n_alpha + k.
 * Evaluation: alpha wrapped into [-pi, pi) and interpolated linearly; linear
 * in log(Re) with Re clamped to [re[0], re[n_re-1]]. */
typedef struct hs_airfoil {
    int n_alpha;              /* number of alpha grid points (>= 2) */
    double alpha0, dalpha;    /* first point (= -pi) and step (> 0) [rad] */
    int n_re;                 /* number of Reynolds-number rows (>= 1) */
    const double *re;         /* [n_re], positive, strictly ascending */
    const double *cl, *cd, *cm; /* [n_re * n_alpha], row = one Re */
    const double *log_re;     /* optional [n_re]: log(re[r]), exactly as libm's log gives it,
                                 so that a lookup takes one log; NULL: computed per lookup
                                 (same result).  hs_model_create fills its own copy's. */
} hs_airfoil_t;

/* The built-in NACA 0015 table (Sheldahl & Klimas 1981; static, read-only). */
const hs_airfoil_t *hs_airfoil_naca0015(void);

/* HS_OK when the table is consistent, HS_EINVAL otherwise: non-NULL arrays;
 * n_alpha >= 2, n_re >= 1; the grid runs from -pi to +pi (each end within
 * 1e-9 rad); re finite, positive, strictly ascending; coefficients finite;
 * cd >= 0; equal values (1e-12 relative) at -pi and +pi. */
int hs_airfoil_check(const hs_airfoil_t *af);

/* Coefficients at angle of attack alpha [rad] and Reynolds number re; any
 * output may be NULL.  NaN alpha or re gives NaN, and so does af == NULL.
 * The table must have passed hs_airfoil_check. */
void hs_airfoil_eval(const hs_airfoil_t *af, double alpha, double re,
                     double *cl, double *cd, double *cm);

/* ------------------------------------------------------------------- model */
typedef struct hs_model hs_model_t;

/* Components that can be switched off (for tests and studies). */
enum hs_component {
    HS_COMP_ROTOR_DYNAMICS = 1u << 0,  /* integrate blade flap-lag (else blades frozen) */
    HS_COMP_ROTOR_AERO = 1u << 1,      /* aerodynamic loads on the main-rotor blades */
    HS_COMP_ROTOR_LOADS = 1u << 2,     /* main-rotor forces and moments act on the body */
    HS_COMP_RIGID_BODY = 1u << 3,      /* integrate the body's velocities and attitude (else the
                                          body is held: constant velocity, rates and attitude) */
    HS_COMP_GROUND_EFFECT = 1u << 4,   /* main-rotor ground effect (Cheeseman & Bennett) */
    HS_COMP_ACTUATORS = 1u << 5,       /* servo dynamics with rate limits (else ideal: the
                                          rotors see the commands, clipped to the limits) */
    HS_COMP_TAIL_ROTOR = 1u << 6,      /* Bailey tail rotor (Section 4) */
    HS_COMP_FUSELAGE = 1u << 7,        /* fuselage coefficient tables (Section 5) */
    HS_COMP_EMPENNAGE = 1u << 8,       /* horizontal and vertical tails (Section 6) */
    HS_COMP_GROUND_CONTACT = 1u << 9,  /* skid contact with the ground plane z = 0 */
    HS_COMP_ALL = 0x3ffu,              /* every component */
    HS_COMP_DEFAULT = 0x1dfu           /* every component but the actuator dynamics (ideal
                                          actuators: commands clipped to the Table 1 limits)
                                          and the ground contact (free flight) */
};

/* Inflow model of the main rotor. */
enum hs_inflow_model {
    HS_INFLOW_DYNAMIC = 0,     /* Pitt-Peters three-state dynamic inflow (Eqs. 62-65) with
                                  Johnson's vortex-ring-state correction and ground effect:
                                  the states lambda_0, lambda_s, lambda_c (hub axes) */
    HS_INFLOW_UNIFORM = 1      /* quasi-steady uniform inflow, solved in each derivative
                                  call from the blade-element thrust (Johnson's momentum
                                  model, valid through the vortex-ring state); the inflow
                                  states are then held */
};

/* Engine and rotor-speed model (Section 3.7). */
enum hs_engine_mode {
    HS_ENGINE_GOVERNED = 0,   /* rotor speed held exactly; required power reported */
    HS_ENGINE_LIMITED = 1,    /* proportional governor up to P_max: the rotor droops beyond */
    HS_ENGINE_OFF = 2         /* no engine: autorotation (Eqs. 70-73) */
};

/* Fuselage force and moment coefficients (Cx, Cy, Cz, Mx, My, Mz, body axes,
 * Eqs. 82-83) on a uniform grid of alpha_f = atan2(w, u) in [-pi, pi] and
 * beta_f = asin(v / |V|) in [-pi/2, pi/2]; c[i][j * n_alpha + k] at
 * (alpha0 + k dalpha, beta0 + j dbeta). */
typedef struct hs_fuselage_table {
    int n_alpha, n_beta;
    double alpha0, dalpha;    /* [rad] */
    double beta0, dbeta;      /* [rad] */
    const double *c[6];       /* [n_beta * n_alpha] each */
} hs_fuselage_table_t;

/* The built-in scaled Bo-105 table (static, read-only; see helisim/data/fuselage_bo105.csv). */
const hs_fuselage_table_t *hs_fuselage_bo105(void);

/* ---------------------------------------------------------------- envelope
 * The region of states in which the model is valid, checked by hs_step (and
 * the batch) after every RK4 step and at the RK4 stage states (see
 * hs_envelope_check).  Every limit can be switched off: +INFINITY for an
 * upper limit, -INFINITY for a lower one (crash: 0).  NaN is rejected.
 * Defaults (hs_options_default; judgments, reasons in csrc/envelope.c):
 * Omega in [0.2, 1.5] Omega_nom, |beta| and |zeta| <= 30 deg, mu <= 0.5,
 * |theta| <= 85 deg, CG height >= 0 m, crash on.
 * Rotor limits (Omega, mu) apply when HS_COMP_ROTOR_AERO is on, the blade
 * limits (beta, zeta) when HS_COMP_ROTOR_DYNAMICS is on, the ground limits
 * (h_min, crash) when HS_COMP_GROUND_CONTACT is on; theta always. */
typedef struct hs_envelope {
    double Omega_min;   /* lowest rotor speed, as a fraction of Omega_nom [-] */
    double Omega_max;   /* highest rotor speed, as a fraction of Omega_nom [-] */
    double beta_max;    /* largest |flap angle| of any blade [rad] */
    double zeta_max;    /* largest |lag angle| of any blade [rad] */
    double mu_max;      /* largest advance ratio |hub velocity in the disk plane wrt the
                           air| / (Omega R_rot) [-] */
    double theta_max;   /* largest |pitch attitude| [rad] (Euler singularity at pi/2, Eq. 4) */
    double h_min;       /* lowest CG height above the ground plane, -x_Z [m] */
    int crash;          /* nonzero: a touching skid end sinking faster than
                           params.crash_speed ends the step with HS_ECRASHED */
} hs_envelope_t;

typedef struct hs_options {
    const hs_airfoil_t *airfoil;  /* main-rotor section table; NULL: built-in NACA 0015 */
    const hs_fuselage_table_t *fuselage;  /* NULL: built-in scaled Bo-105 */
    unsigned components;          /* enum hs_component bits; HS_COMP_DEFAULT by default */
    int inflow;                   /* enum hs_inflow_model */
    int engine;                   /* enum hs_engine_mode */
    hs_envelope_t envelope;       /* state envelope checked in hs_step (defaults above) */
} hs_options_t;

/* Default options: built-in airfoil, HS_COMP_DEFAULT, dynamic inflow, governed engine,
 * the default envelope. */
void hs_options_default(hs_options_t *opt);

/* Validate p (and opt; NULL = defaults), compute derived constants, copy the
 * airfoil table and build the immutable model.  On HS_EPARAM, msg (if not
 * NULL) names the offending parameter or option. */
int hs_model_create(const hs_params_t *p, const hs_options_t *opt, hs_model_t **out,
                    char *msg, size_t msglen);
void hs_model_free(hs_model_t *m);

const hs_params_t *hs_model_params(const hs_model_t *m);
const hs_derived_t *hs_model_derived(const hs_model_t *m);
int hs_model_nx(const hs_model_t *m);
const hs_envelope_t *hs_model_envelope(const hs_model_t *m);   /* the model's envelope */

/* ------------------------------------------------------------- diagnostics */
typedef struct hs_blade_loads {
    double psi, theta;           /* azimuth, pitch at the flap hinge [rad] */
    double F_aero[3];            /* aerodynamic force on the blade, body axes [N] */
    double M_aero_hub[3];        /* its moment about the hub centre [N m] */
    double Q_beta_aero, Q_zeta_aero;  /* generalized aerodynamic forces [N m] */
    double Q_beta_grav, Q_zeta_grav;  /* generalized gravity forces [N m] */
    double beta_ddot, zeta_ddot; /* flap and lag accelerations [rad/s^2] */
} hs_blade_loads_t;

typedef struct hs_loads {
    double F_MR[3], M_MR[3];     /* main rotor on the body: force, moment about the CG [N, N m] */
    double F_MR_aero[3];         /* aerodynamic part of F_MR (Eq. 66) [N] */
    double M_MR_aero_hub[3];     /* aerodynamic moment about the hub [N m] */
    double F_MR_inertial[3];     /* blade inertial reaction on the hub [N] */
    double M_MR_inertial_hub[3]; /* its moment about the hub [N m] */
    double thrust;               /* -F_MR_aero z (up positive) [N] */
    double torque;               /* aerodynamic torque opposing rotation, M_zMRa of Eq. 72 [N m] */
    double power;                /* torque * Omega, Eq. 72 [W] */
    double C_T;                  /* thrust coefficient T / (rho pi R^2 (Omega R)^2) [-] */
    double lambda[3];            /* inflow used (lambda_0, lambda_s, lambda_c) [-] */
    double mu, mu_z;             /* advance ratio, axial inflow ratio (climb positive) [-] */
    double beta_0, beta_1c, beta_1s;  /* tip-path-plane coning and tilts [rad] */
    double F_total[3], M_total[3];    /* every load on the body except gravity [N, N m] */
    double accel_b[6];           /* body accelerations udot..rdot */
    int inflow_iterations;       /* iterations of the quasi-steady inflow solve */
    double k_ground;             /* ground-effect factor on the induced velocity (1: none) */
    double P_shaft;              /* shaft power delivered to the rotor [W] */
    double Omega_dot;            /* rotor acceleration [rad/s^2] */
    int engine_mode;             /* enum hs_engine_mode in effect */
    double controls[HS_NU];      /* control positions the rotors see [rad] */
    int saturated[HS_NU];        /* 1: command clipped to the position limit, 2: rate limited */
    double F_TR[3], M_TR[3];     /* tail rotor [N, N m about the CG] */
    double thrust_TR, power_TR;  /* tail-rotor thrust along (0, Gamma, 0) [N], power [W] */
    int converged_TR;            /* tail-rotor inflow iteration converged */
    double F_fus[3], M_fus[3];   /* fuselage */
    double F_HT[3], M_HT[3];     /* horizontal tail */
    double F_VT[3], M_VT[3];     /* vertical tail */
    double F_ground[3], M_ground[3];  /* skid contact */
    int ground_contacts;         /* skid ends touching the ground */
    double sink_rate;            /* largest touchdown sink rate of a touching skid end [m/s] */
    int crash;                   /* sink rate above params.crash_speed */
    int n_b;                     /* blades filled in below */
    hs_blade_loads_t blade[HS_MAX_BLADES];
    /* whole vehicle (body + blades at their actual positions), for invariant checks */
    double momentum_b[3];        /* linear momentum, body axes [kg m/s] */
    double angmom_b[3];          /* angular momentum about the reference point O, body axes [kg m^2/s] */
    double kinetic_energy;       /* kinetic energy [J] */
    double spring_energy;        /* hinge-spring energy sum K_S beta^2/2 + K_S zeta^2/2 [J] */
    double torque_shaft;         /* torque the drive (engine, minus the tail rotor's load when
                                    tail_rotor_drive) applies to the main rotor [N m] */
} hs_loads_t;

/* Kinematics of one blade (paper Eqs. 9, 18-24), all in body axes: every
 * quantity is linear in the distance r from the flap hinge, stored as (value
 * at r = 0, slope). */
typedef struct hs_blade_kin {
    double psi, theta;          /* azimuth, pitch at the flap hinge (Eq. 23) [rad] */
    double beta, zeta, beta_dot, zeta_dot;  /* beta: geometric flap angle, precone beta_P
                                               included (state + beta_P) [rad] */
    double T_bl[9];             /* blade frame -> body axes, row-major (columns: chord, span, normal) */
    double P0[3], P1[3];        /* position wrt the hub centre: P = P0 + r P1 (Eq. 9) [m, -] */
    double Pd0[3], Pd1[3];      /* velocity relative to the body, dP/dt in F_HB */
    double V0[3], V1[3];        /* inertial velocity (Eq. 18) [m/s, 1/s] */
    double dbeta1[3];           /* dP/dbeta = r dbeta1 (Eq. 44) */
    double dzeta0[3], dzeta1[3];/* dP/dzeta = dzeta0 + r dzeta1 (Eqs. 45-46) */
} hs_blade_kin_t;

/* Kinematics of blade k (0..N_b-1) at state x with the input's controls.
 * HS_EINVAL for NULL or k out of range, HS_ENONFINITE for a non-finite x or
 * control, HS_EDIVERGED for a non-finite result. */
int hs_blade_kinematics(const hs_model_t *m, const double *x, const hs_input_t *in, int k,
                        hs_blade_kin_t *out);

/* Loads and rotor diagnostics at (t, x, input), the same computation as
 * hs_derivative, and the same status, except HS_EDIVERGED where only an
 * energy diagnostic (spring_energy, kinetic_energy: quadratic in the state)
 * overflowed, e.g. at a flap angle of 1e224 rad, where hs_derivative's
 * linear terms are still finite (the loads are filled then). */
int hs_loads(const hs_model_t *m, double t, const double *x, const hs_input_t *in,
             hs_loads_t *out);

/* State derivative xdot = f(t, x, input) of the whole vehicle: rigid body
 * (Eqs. 1-5) under the sum of the components' loads (Eq. 6) plus
 * input->force_b / moment_b; per-blade flap-lag dynamics (Eqs. 25-61);
 * inflow (Eq. 62); rotor speed and engine (Eqs. 70-73); actuators.  States
 * of switched-off components are held constant; the rotor azimuth always
 * integrates the rotor speed.
 * Returns HS_ENONFINITE for a non-finite t, state or input; HS_EDOMAIN for
 * x[HS_OMEGA] < 0 or |theta| = 90 deg (Euler-angle kinematics, Eq. 4);
 * HS_EDIVERGED when a computed value (derivative or, for hs_loads, any load)
 * is not finite; HS_ESINGULAR when the coupled blade-body system is. */
int hs_derivative(const hs_model_t *m, double t, const double *x,
                  const hs_input_t *in, double *xdot);

/* Advance x (in place) and *t by nsteps fixed RK4 steps of size dt [s].
 * dt <= 0 selects the default step hs_model_derived(m)->dt_default.
 * The state x is checked against the envelope first, then every step as in
 * hs_rk4_step: HS_EENVELOPE / HS_ECRASHED at the first step that leaves it.
 * On error x and *t hold the last good step (hs_rk4_step from there tells
 * what left the envelope): HS_ENONFINITE for a non-finite x, input, t or dt
 * passed in; HS_EDIVERGED when the state becomes non-finite within a step;
 * the statuses of hs_derivative otherwise. */
int hs_step(const hs_model_t *m, double *t, double *x, const hs_input_t *in,
            double dt, int nsteps);

/* ------------------------------------------------------ envelope checks */
/* Codes of *which for quantities derived from the state (state entries use
 * their index, enum hs_state_index / HS_X_BLADE0 + 4 k + enum hs_blade_index). */
enum hs_envelope_which {
    HS_ENV_NONE = -1,        /* no violation */
    HS_ENV_MU = -2,          /* advance ratio */
    HS_ENV_SINK_RATE = -3    /* touchdown sink rate of a skid end [m/s] */
};

/* What left the envelope, and where. */
typedef struct hs_violation {
    int status;     /* HS_OK, HS_EENVELOPE, HS_ECRASHED or HS_ENONFINITE */
    int which;      /* state index, or enum hs_envelope_which */
    double value;   /* the offending value, in the unit of the limit: Omega [rad/s],
                       angles [rad], mu [-], CG height above ground [m], sink rate [m/s] */
    double limit;   /* the limit it crossed, same unit (Omega limits as rad/s) */
    int stage;      /* where hs_step / hs_rk4_step found it: 0 the state the step
                       starts from, 1..3 the RK4 stage state of k2..k4, 4 the step's result */
} hs_violation_t;

/* Check state x against the model's envelope (opt.envelope).  in (may be NULL:
 * still air) gives the wind for the advance ratio.  Returns HS_OK,
 * HS_ENONFINITE (a NaN/Inf state entry), HS_EENVELOPE or HS_ECRASHED; v (may
 * be NULL) says which quantity, its value and the limit (v->stage = 0).
 * HS_EINVAL for m or x NULL.  No allocation; safe from any thread. */
int hs_envelope_check(const hs_model_t *m, const double *x, const hs_input_t *in,
                      hs_violation_t *v);

/* The envelope's fields, for bindings (group "envelope"; offsets into hs_envelope_t,
 * kind HS_PARAM_DOUBLE or HS_PARAM_INT). */
int hs_envelope_field_count(void);
const hs_param_info_t *hs_envelope_field_info(int i);   /* NULL when out of range */

/* Check an envelope's own rules (no NaN; Omega_min < Omega_max; beta_max,
 * zeta_max, mu_max, theta_max > 0; h_min < +Inf).  HS_EPARAM with a message
 * naming the field otherwise. */
int hs_envelope_validate(const hs_envelope_t *e, char *msg, size_t msglen);

/* One RK4 step of size dt > 0 from (t, x) into xnew (x is not changed), with
 * the envelope checked at the stage states (state limits only) and at xnew
 * (every limit).  Returns HS_OK, a status of hs_derivative, HS_ENONFINITE,
 * HS_EENVELOPE or HS_ECRASHED; v (may be NULL) tells what and at which stage.
 * hs_step is this in a loop; the batch steps each vehicle with it. */
int hs_rk4_step(const hs_model_t *m, double t, const double *x, const hs_input_t *in,
                double dt, double *xnew, hs_violation_t *v);

/* ------------------------------------------------------- trim (Section 7.1) */
/* Revolution average of the free vehicle's derivative along the periodic
 * orbit of the rotor and inflow states, with the body held. */
typedef struct hs_average {
    double x_start[HS_NX_MAX];  /* settled state at the start of the averaged revolution */
    double xdot[HS_NX_MAX];     /* revolution-averaged derivative (body free) */
    double power, thrust, torque, power_TR;   /* averaged main/tail-rotor loads [W, N, N m, W] */
    double F_MR[3], M_MR[3];    /* averaged main-rotor loads on the body (CG) */
    double lambda[3];           /* averaged inflow */
    double beta_0, beta_1c, beta_1s;   /* averaged tip-path plane [rad] */
} hs_average_t;

/* Hold the body of state x (velocities, attitude, rates; and the rotor speed
 * and shaft power when hold_omega) and time-march the rotor, inflow and
 * actuator states for settle_revs revolutions (RK4, 24 steps a revolution at
 * the rotor speed of x), then average the free vehicle's derivative over one
 * more revolution.  x is advanced (to the end of the averaged revolution).
 * interrupt (may be NULL) is polled with ctx once per revolution.
 * HS_EINVAL when the model holds the body (HS_COMP_RIGID_BODY off),
 * settle_revs < 0 or x[HS_OMEGA] <= 0; HS_ENONFINITE for a non-finite x or
 * input; HS_EDIVERGED when the march diverges; HS_EINTERRUPTED. */
int hs_periodic_average(const hs_model_t *m, double *x, const hs_input_t *in, int settle_revs,
                        int hold_omega, hs_interrupt_fn interrupt, void *ctx, hs_average_t *avg);

typedef struct hs_trim_spec {
    double V_ned[3];     /* inertial velocity (V_N, V_E, V_Z) in F_o, V_Z DOWN positive [m/s] */
    double pqr[3];       /* body rates [rad/s] (zero, or a steady turn) */
    double psi;          /* heading [rad] */
    double altitude;     /* CG height above the ground [m], >= 0 (else HS_EINVAL) */
    double wind_E[3];    /* constant wind in F_E [m/s] */
    int autorotation;    /* 0: engine on, Omega = Omega_nom; 1: engine off, Omega solved
                            with the extra equation dOmega/dt = 0 */
    int use_guess;       /* 1: start from guess[] (theta_0, theta_1c, theta_1s, theta_TR,
                            phi, theta, Omega); 0: a momentum-theory hover guess */
    double guess[7];
    int use_x_guess;     /* 1: warm-start the rotor and inflow states from x_guess */
    double x_guess[HS_NX_MAX];
    int settle_revs;     /* revolutions of time-marching before averaging (default 8) */
    int max_iter;        /* Newton iterations (default 40) */
    double tol;          /* on the largest averaged acceleration [m/s^2, rad/s^2] (default 1e-4);
                            finite and > 0 */
    hs_interrupt_fn interrupt;  /* polled once per revolution of work (NULL: never) */
    void *interrupt_ctx;        /* its argument */
} hs_trim_spec_t;

typedef struct hs_trim_result {
    double controls[HS_NU];   /* trimmed controls [rad] */
    double phi, theta;        /* trimmed roll and pitch [rad] */
    double Omega;             /* rotor speed [rad/s] (Omega_nom unless autorotation) */
    double x[HS_NX_MAX];      /* periodic state to start a simulation from */
    double residual[7];       /* averaged dV_N/dt, dV_E/dt, dV_Z/dt, dp/dt, dq/dt, dr/dt,
                                 dOmega/dt (autorotation) */
    double residual_norm;     /* largest |residual| */
    int iterations, n_unknowns;
    double power, thrust, torque, power_TR;   /* revolution averages [W, N, N m, W] */
    double lambda[3];
    double beta_0, beta_1c, beta_1s;
    int at_limit;             /* bit i set: unknown i sits at its bound */
    int power_limited;        /* engine on, HS_ENGINE_LIMITED: +1 the load (main rotor, and
                                 the geared tail rotor) exceeds P_max, -1 it is negative
                                 (the rotors drive the shaft): the engine cannot hold
                                 Omega_nom, the point is no equilibrium (HS_ENOCONV);
                                 else 0 */
} hs_trim_result_t;

/* Defaults: zero velocity, rates and heading, 30 m, engine on, 8 settling
 * revolutions, 40 iterations, tolerance 1e-4. */
void hs_trim_spec_default(hs_trim_spec_t *spec);

/* Newton trim.  HS_OK when the residual is below spec->tol; HS_ENOCONV with
 * the best point found (and its residuals) in res otherwise, and when a
 * power-limited engine cannot deliver the load (res->power_limited); HS_EINVAL for a
 * bad spec (settle_revs, max_iter < 1, tol not finite > 0); HS_EINTERRUPTED
 * when spec->interrupt asked to stop (polled on the caller's thread only: once
 * per revolution of its own work, and after each Jacobian).  The Jacobian's
 * columns run concurrently on a batch thread pool made for the call (one
 * thread per CPU, at most one per unknown; results do not depend on it);
 * HS_ENOMEM when it cannot be made. */
int hs_trim(const hs_model_t *m, const hs_trim_spec_t *spec, hs_trim_result_t *res);

/* ------------------------------------------------------------- turbulence
 * Dryden continuous random turbulence, MIL-F-8785C low-altitude model; one
 * generator per vehicle, owned by the caller (see csrc/turbulence.h for the
 * model, discretisation, frames and RNG).  Feed the gust to hs_input_t.wind_E
 * (hs_dryden_to_earth). */
/* Default airspeed floor [m/s] (see above). */
#define HS_DRYDEN_V_MIN 1.0

/* Altitude range of the low-altitude model [m]: the formulas are evaluated
 * at the altitude clamped to [10 ft, 1000 ft].  MIL-F-8785C defines the model
 * below 1000 ft (at 1000 ft it gives L_u = L_v = L_w = 1000 ft and equal
 * intensities); below 10 ft L_w = h would shrink to the size of the vehicle,
 * where a frozen one-dimensional field means nothing, so the 10 ft values
 * are held (a vehicle on the ground or in ground effect). */
#define HS_DRYDEN_H_MIN_M (10.0 * 0.3048)
#define HS_DRYDEN_H_MAX_M (1000.0 * 0.3048)

typedef struct hs_dryden {
    uint64_t rng[4];   /* xoshiro256** state */
    double s[5];       /* normalised filter states: u: s[0]; v: (z1, z2) = s[1], s[2];
                          w: (z1, z2) = s[3], s[4] */
    double sigma[3];   /* intensities sigma_u, sigma_v, sigma_w [m/s] */
    double L[3];       /* scale lengths L_u, L_v, L_w [m] */
    double v_min;      /* airspeed floor [m/s], HS_DRYDEN_V_MIN after init */
} hs_dryden_t;

/* sizeof(hs_dryden_t), for bindings that treat it as an opaque buffer. */
size_t hs_dryden_sizeof(void);

/* Seed the RNG, draw the filter states from their stationary distribution,
 * set zero intensity (sigma = 0, so the gusts are zero until a setter is
 * called) with the low-altitude scales at 10 m, and v_min = HS_DRYDEN_V_MIN.
 * Any seed is valid (seed 0 included).  Returns HS_EINVAL for d == NULL. */
int hs_dryden_init(hs_dryden_t *d, uint64_t seed);

/* Low-altitude intensities and scales of MIL-F-8785C at altitude_m above
 * ground [m] (clamped to [HS_DRYDEN_H_MIN_M, HS_DRYDEN_H_MAX_M]) for the
 * wind speed at 20 ft W20_mps [m/s] (light turbulence 15 kt = 7.7 m/s,
 * moderate 30 kt, severe 45 kt).  Filter states are kept.
 * HS_EINVAL: d NULL or W20 < 0; HS_ENONFINITE: a NaN/Inf argument.
 * On error *d is unchanged. */
int hs_dryden_set(hs_dryden_t *d, double altitude_m, double W20_mps);

/* General setter: intensities sigma[3] >= 0 [m/s] and scales L[3] > 0 [m]
 * for (u, v, w).  Filter states are kept.  HS_EINVAL / HS_ENONFINITE as
 * above; on error *d is unchanged. */
int hs_dryden_set_params(hs_dryden_t *d, const double sigma[3], const double L[3]);

/* Current intensities and scales (any pointer may be NULL: nothing written). */
void hs_dryden_get_params(const hs_dryden_t *d, double sigma[3], double L[3]);

/* Advance the three shaping filters over dt [s] at airspeed airspeed_mps
 * [m/s] (|V| is used, floored at d->v_min) and write the gust velocity
 * (u_g, v_g, w_g) [m/s] in turbulence axes (see above) to gust.  dt = 0
 * returns the current gust without advancing; dt = +Inf draws a new,
 * independent stationary sample.  Consumes exactly 6 Gaussian samples
 * (3 polar pairs, 5 used) per call with dt > 0.
 * HS_EINVAL: NULL pointer, dt < 0, or a generator that hs_dryden_init never
 * set up (all-zero RNG state, scales not > 0, intensities not finite >= 0);
 * HS_ENONFINITE: NaN dt or NaN/Inf airspeed; HS_EDIVERGED: the gust overflows.
 * On error the state is unchanged and gust is not written. */
int hs_dryden_step(hs_dryden_t *d, double airspeed_mps, double dt, double gust[3]);

/* The gust of the current state, without advancing (NULL pointers: no-op). */
void hs_dryden_gust(const hs_dryden_t *d, double gust[3]);

/* Rotate a turbulence-axes gust into F_E (north-east-down): chi is the
 * azimuth of the turbulence x axis (direction the mean relative wind blows
 * along the vehicle's path, i.e. the horizontal flight-path/track angle
 * relative to the air) from north, positive towards east [rad].  NULL
 * pointers: no-op. */
void hs_dryden_to_earth(const double gust[3], double chi, double gust_E[3]);

/* ---- the RNG, exposed for tests and other stochastic components ---- */
/* Seed a xoshiro256** state from a 64-bit seed with splitmix64 (s NULL: no-op). */
void hs_rng_seed(uint64_t s[4], uint64_t seed);
/* Next 64-bit output of xoshiro256** (s NULL: 0). */
uint64_t hs_rng_next(uint64_t s[4]);
/* Uniform double in [0, 1) from the top 53 bits. */
double hs_rng_uniform(uint64_t s[4]);
/* Two independent standard normal samples (Marsaglia's polar method).
 * HS_EINVAL (and NaN samples) for NULL pointers or the all-zero state of a
 * never-seeded generator, which would make the rejection loop endless. */
int hs_rng_normal2(uint64_t s[4], double *z0, double *z1);


/* ------------------------------------------------------- batched stepping
 * N vehicles sharing one immutable model, stepped together (csrc/batch.c).
 * The batch owns its memory: the states as one contiguous row-major (N, nx)
 * block (vehicle i at state + i nx), a time [s], a status (enum hs_status;
 * HS_OK while the vehicle runs) and a "which state" index per vehicle (the
 * state entry that made it fail, -1 when none is named).
 * Two paths (hs_batch_set_kernel): with HS_KERNEL_SCALAR each vehicle is
 * advanced by hs_step() itself, so a batch of N gives, bit for bit, what N
 * hs_step() calls give.  The vector kernels (the default for
 * HS_BATCH_VECTOR_MIN vehicles or more, HS_KERNEL_AUTO) run the same RK4 with
 * the same envelope checks on blocks of HS_BATCH_BLOCK vehicles in lock step and evaluate together, vectorised
 * across the vehicles, the main rotor's blade-element stations and the
 * sines and cosines of the blades' angles (the lane kernels that hs_step
 * runs on one vehicle's blades), the tail rotors' induced inflow and the
 * coupled solves (lane versions of the single-vehicle code, the same
 * operations in the same order): they give the scalar path's results bit
 * for bit (tests/test_batch.py), whatever the instruction set.  On either path a vehicle's result does not
 * depend on the thread count, on where it sits in the batch or on the other
 * vehicles.  A vehicle whose step fails is frozen at its last good RK4 step with
 * the step's status and is skipped by later calls until hs_batch_reset();
 * the others go on.  A pool of worker threads is created once with the batch
 * (contiguous blocks of vehicles, one per thread); hs_batch_step neither
 * allocates nor touches global state.  One hs_batch_step() call at a time per
 * batch (different batches may run concurrently, also on one model). */
typedef struct hs_batch hs_batch_t;

/* The vector kernels' block: vehicles evaluated together; and the batch size
 * from which HS_KERNEL_AUTO picks them (a block at least a quarter full:
 * below that the mostly empty lanes cost more than the scalar path; measured
 * at 8 vehicles: avx512 1.9x, avx2 1.6x, baseline 1.1x the scalar kernel;
 * README "Benchmarks"). */
#define HS_BATCH_BLOCK 32
#define HS_BATCH_VECTOR_MIN 8

/* Create a batch of n >= 1 vehicles on model m (which must outlive it) with
 * `threads` worker threads in all (threads <= 0: the number of online
 * processors; at most n are used).  States, times and "which" entries start at
 * zero, statuses at HS_OK.  HS_EINVAL for a NULL pointer or n < 1; HS_ENOMEM
 * when memory or threads cannot be had. */
int hs_batch_create(const hs_model_t *m, int n, int threads, hs_batch_t **out);
/* Stop the threads and free the batch (NULL: nothing). */
void hs_batch_free(hs_batch_t *b);

int hs_batch_n(const hs_batch_t *b);        /* number of vehicles */
int hs_batch_nx(const hs_batch_t *b);       /* state length of one vehicle */
int hs_batch_threads(const hs_batch_t *b);  /* threads in use (the caller's included) */
double *hs_batch_state(hs_batch_t *b);      /* (n, nx) row-major, writable */
double *hs_batch_time(hs_batch_t *b);       /* (n) [s], writable */
const int *hs_batch_status(const hs_batch_t *b); /* (n) enum hs_status */
const int *hs_batch_which(const hs_batch_t *b);  /* (n) failing state index, a negative
                                                    enum hs_envelope_which code, or -1 */

/* Kernels of the batch's step.  SCALAR: hs_step per vehicle.  GENERIC: the
 * vector path compiled for the build's generic target ("baseline": x86-64
 * SSE2, or "portable" on other CPUs).  AVX2, AVX512: the same code compiled
 * for those instruction sets (x86-64 builds with GCC or clang), used when the
 * CPU has them.  AUTO: the widest available. */
enum hs_kernel {
    HS_KERNEL_AUTO = -1,
    HS_KERNEL_SCALAR = 0,
    HS_KERNEL_GENERIC = 1,
    HS_KERNEL_AVX2 = 2,
    HS_KERNEL_AVX512 = 3
};
/* 1 when this build can run `kernel` on this CPU (AUTO, SCALAR, GENERIC:
 * always), else 0 (unknown values too). */
int hs_kernel_available(int kernel);
/* AUTO -> the widest available vector kernel; an available kernel -> itself;
 * otherwise -2. */
int hs_kernel_resolve(int kernel);
/* "auto", "scalar", "baseline" or "portable" (GENERIC), "avx2", "avx512";
 * NULL for an unknown value. */
const char *hs_kernel_name(int kernel);

/* Choose the kernel of b's later steps (batches start with AUTO, resolved).
 * For a batch, AUTO is the widest vector kernel when it has at least
 * HS_BATCH_VECTOR_MIN vehicles (a quarter block), else SCALAR (a block would run
 * mostly empty lanes, which is slower).  HS_EINVAL for b NULL or a kernel that is unknown or not
 * available here. */
int hs_batch_set_kernel(hs_batch_t *b, int kernel);
/* The resolved kernel in use (never AUTO). */
int hs_batch_kernel(const hs_batch_t *b);

/* Advance every running vehicle by nsteps >= 0 RK4 steps of dt [s] (dt <= 0:
 * the model's dt_default) with its inputs held over the call.  Inputs, row i
 * for vehicle i, row-major: controls (n, HS_NU) [rad], required; wind_E
 * (n, 3) [m/s] in F_E, force_b (n, 3) [N] and moment_b (n, 3) [N m] in body
 * axes, engine_failed (n) (nonzero: failed): each may be NULL (zero);
 * active (n) or NULL (all): vehicles with active[i] == 0 are left as they are
 * (state, time and status).
 * Returns HS_EINVAL for bad arguments (nothing stepped), HS_ENONFINITE for a
 * non-finite dt, else HS_OK; the per-vehicle outcome is in
 * hs_batch_status().  n_failed (may be NULL) receives the number of vehicles
 * that are stopped after the call. */
int hs_batch_step(hs_batch_t *b, const double *controls, const double *wind_E,
                  const double *force_b, const double *moment_b, const int *engine_failed,
                  const int *active, double dt, int nsteps, int *n_failed);

/* Restart vehicle i: copy x (nx entries; NULL keeps the state) into its row,
 * set its time to t and its status to HS_OK.  HS_EINVAL for a bad index or a
 * non-finite x or t (nothing changed then). */
int hs_batch_reset(hs_batch_t *b, int i, const double *x, double t);

/* Run fn(ctx, i) for i = 0..count-1 on the batch's threads (contiguous
 * blocks, the caller's thread included) and return when all are done: for
 * independent evaluations such as the columns of a finite-difference
 * Jacobian.  fn must be safe to call concurrently for different i.  The
 * batch's vehicles are not touched.  HS_EINVAL for b or fn NULL, count < 0. */
int hs_batch_map(hs_batch_t *b, int count, void (*fn)(void *ctx, int i), void *ctx);

/* hs_periodic_average() of every vehicle of b (its row of the state block,
 * advanced as that function does), concurrently: controls (n, HS_NU),
 * wind_E (n, 3) or NULL, engine_failed (n) or NULL; avg[i] and status[i]
 * receive vehicle i's average and status (a stopped vehicle is skipped and
 * keeps its status).  Vehicle statuses and times are not changed.  With the
 * scalar kernel each vehicle goes through hs_periodic_average itself (bit for
 * bit); with a vector kernel the held-body RK4 of groups of HS_BATCH_BLOCK
 * runs on the vector path (the same bits). */
int hs_batch_periodic_average(hs_batch_t *b, const double *controls, const double *wind_E,
                              const int *engine_failed, int settle_revs, int hold_omega,
                              hs_average_t *avg, int *status);

/* ------------------------------------------------------------ frames, maths */
/* T_ob of Eq. 5 (body -> F_o), row-major (T NULL: no-op). */
void hs_T_ob(double phi, double theta, double psi, double T[9]);

/* Eigenvalues (wr + i wi) and right eigenvectors of the n x n row-major A
 * (LAPACKE dgeev; A is overwritten), n <= 64.  vr (n x n, row-major, may be
 * NULL): column j is the eigenvector of eigenvalue j; for a complex pair
 * (j, j+1) columns j and j+1 hold its real and imaginary parts.
 * HS_ENONFINITE for a non-finite A, HS_EDIVERGED for a non-finite result. */
int hs_linalg_eig(int n, double *A, double *wr, double *wi, double *vr);

/* Solve A X = B for X (LAPACKE dgesv), n <= 64, nrhs <= 64.  A is n x n
 * row-major and is overwritten by its LU factors; B is n x nrhs row-major and
 * is overwritten by X.  HS_ENONFINITE for a non-finite A or B; HS_ESINGULAR
 * for a singular A, or when X is not finite (A numerically singular for B).
 * No allocation. */
int hs_linalg_solve(int n, int nrhs, double *A, double *B);

#ifdef __cplusplus
}
#endif
#endif /* HELISIM_H */

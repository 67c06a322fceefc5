/*
 * params.c - model parameters: the built-in Align T-REX values (paper
 * Table 1), the parameter table used by bindings and files, validation, and
 * the derived constants computed once at model creation.
 */
#include "helisim.h"
#include "params.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG (3.14159265358979323846 / 180.0)

int hs_params_trex(hs_params_t *p)
{
    if (p == NULL) return HS_EINVAL;
    memset(p, 0, sizeof *p);
    /* environment */
    p->rho = 1.2367;
    p->T_static = 273.15 + 15.0;
    p->gamma_air = 1.4;
    p->R_air = 287.05;
    p->g = 9.812;
    /* not in Table 1: ISA sea-level value, Sutherland's law at 288.15 K */
    p->mu_air = 1.7894e-5;
    /* vehicle */
    p->mass = 7.75;
    p->I_xx = 0.2218;
    p->I_yy = 0.5160;
    p->I_zz = 0.3141;
    p->I_yz = 0.0;
    p->I_xz = 0.0014;
    p->I_xy = 0.0;
    p->x_fus = 0.0;
    p->y_fus = 0.0;
    p->z_fus = 0.017;
    /* actuators */
    p->theta_0_min = -13.0 * DEG;  p->theta_0_max = 13.0 * DEG;
    p->theta_1c_min = -6.0 * DEG;  p->theta_1c_max = 6.0 * DEG;
    p->theta_1s_min = -6.0 * DEG;  p->theta_1s_max = 6.0 * DEG;
    p->theta_TR_min = -20.0 * DEG; p->theta_TR_max = 20.0 * DEG;
    p->theta_0_rate_max = 52.0 * DEG;
    p->theta_1c_rate_max = 52.0 * DEG;
    p->theta_1s_rate_max = 52.0 * DEG;
    p->theta_TR_rate_max = 120.0 * DEG;
    /* not in Table 1: a hobby-grade digital servo, ~10 Hz small-signal bandwidth */
    p->actuator_bandwidth = 60.0;
    /* main rotor */
    p->Gamma = -1;
    p->N_b = 2;
    p->Omega_nom = 141.37;
    p->R_rot = 0.9;
    p->M_bl = 0.2875;
    p->K_S_beta = 162.69;
    p->K_D_beta = 0.0;
    p->K_S_zeta = 0.0;
    p->K_D_zeta = 5.0;
    p->e_P = 0.03;
    p->e_L = 0.06;
    p->e_F = 0.01;
    p->r_c = 0.0;
    p->c_bl = 0.064;
    p->theta_wash = 0.0;
    p->y_G_bl = 0.4;
    p->psi_PA = 0.0;
    p->beta_P = 0.0;
    p->K_theta_beta = 0.0;
    p->K_theta_zeta = 0.0;
    p->B_tip = 0.97;
    p->x_H = 0.01;
    p->y_H = 0.0;
    p->z_H = -0.213;
    /* tail rotor */
    p->N_b_TR = 2;
    p->Omega_TR_nom = 612.61;
    p->R_TR = 0.14;
    p->delta3_TR = 0.0;
    p->theta_bias_TR = 0.0;
    p->dbeta0_dT_TR = 0.0;
    p->b_t1 = 0.927;
    p->v_bl = 20.0;
    p->c_TR = 0.0316;
    p->B_TR = 0.92;
    p->cl_alpha_TR = 5.92;
    p->CD_TR = 0.0082;
    p->x_TR = -1.015;
    p->y_TR = -0.0575;
    p->z_TR = -0.034;
    /* engine: not in Table 1.  P_max: about 2.5 times the hover power of the
     * model (~650 W), the margin of a 700-class helicopter's power system;
     * tau_p: the paper leaves it to identify, 0.2 s is taken for an electric
     * drive spinning down; tau_engine 0.05 s; governor gain 5 1/s. */
    p->P_max = 1600.0;
    p->tau_p = 0.2;
    p->tau_engine = 0.05;
    p->k_gov = 5.0;
    /* fuselage: Bo-105 reference area and length (HEROES) scaled by the rotor
     * radius ratio 0.9 / 4.91 (helisim/data/fuselage_bo105.csv) */
    p->S_ref_fus = 0.25199;
    p->L_ref_fus = 1.56904;
    /* tails: areas 0 (the paper's FLIGHTLAB comparison had none).  Estimates
     * for a T-REX-size helicopter, to use with S_HT = 0.010, S_VT = 0.012 m^2:
     * positions below; lift slopes from Helmbold's low-aspect-ratio formula,
     * cd90 from Hoerner (flat plate) */
    p->S_HT = 0.0;
    p->x_HT = -0.75; p->y_HT = 0.0; p->z_HT = -0.03;
    p->cl_alpha_HT = 2.8;
    p->S_VT = 0.0;
    p->x_VT = -1.0; p->y_VT = 0.0; p->z_VT = -0.05;
    p->cl_alpha_VT = 2.6;
    p->cd0_tail = 0.01;
    p->cd90_tail = 1.2;
    /* skids: engineering estimates (csrc/ground.c): 3.8 mm static deflection,
     * heave damping ratio 0.7 */
    p->skid_x_front = 0.20; p->skid_x_rear = -0.20;
    p->skid_y = 0.12; p->skid_z = 0.25;
    p->k_skid = 5000.0;
    p->c_skid = 140.0;
    p->mu_skid = 0.5;
    p->v_slip_skid = 0.05;
    p->crash_speed = 2.0;
    /* a free-wheeling main rotor drives the tail rotor (departure from the
     * paper's Eq. 72; 0 restores it) */
    p->tail_rotor_drive = 1;
    /* not in Table 1 (the paper neglects it, Section 3.1 assumption 3): the parts
     * that turn with the rotor inboard of the blades, an engineering estimate for a
     * 700-class electric drive: hub, grips, main gear, the tail rotor and its drive
     * referred to the main shaft (gear ratio 4.33 squared) ~0.003 kg m^2, and the
     * motor's rotor (~1.2e-4 kg m^2) through the ~9:1 pinion, ~0.010 kg m^2, the motor
     * taken as staying geared to the rotor after a failure.  With the rotor free
     * (engine off or power-limited) the lag damper couples the blades to this
     * inertia in a fast, heavily damped mode, about -K_D_zeta N_b / (inertia left
     * when the hub counter-rotates): -1000 1/s here, inside RK4's stability limit at
     * the default step (1/24 rev: lambda dt = -1.85 > -2.78); with I_hub = 0 it is
     * -12000 1/s and needs a step below 1/300 rev.  So 0.013 is also about the
     * smallest hub inertia the paper's 1/24-rev step tolerates: with a one-way
     * bearing that lets the motor freewheel after a failure, the physical
     * engine-off value is nearer 0.003, and the model then cuts its default step
     * (dt_default, below).  Effect: the rotor's polar inertia J = N_b I_b + I_hub
     * is 7.5 % above the paper's N_b I_b (0.187 against 0.174 kg m^2), which slows
     * the rotor-speed decay after a failure by as much. */
    p->I_hub = 0.013;
    /* no shaft tilt, tails at zero incidence (Table 1 gives none) */
    p->gamma_s = 0.0;
    p->i_HT = 0.0;
    p->i_VT = 0.0;
    p->cant_TR = 0.0;
    return HS_OK;
}

/* Per-parameter rule, checked by hs_params_validate. */
enum rule {
    R_FINITE,      /* any finite value */
    R_POS,         /* > 0 */
    R_NONNEG,      /* >= 0 */
    R_FRACTION,    /* 0 < x <= 1 */
    R_SIGN,        /* integer, +1 or -1 */
    R_BLADES,      /* integer, 1..HS_MAX_BLADES */
    R_FLAG         /* integer, 0 or 1 */
};

typedef struct entry {
    hs_param_info_t info;
    int rule;
} entry_t;

#define D(field, unit, group, doc, rule) \
    {{#field, unit, group, doc, HS_PARAM_DOUBLE, offsetof(hs_params_t, field)}, rule}
#define I(field, unit, group, doc, rule) \
    {{#field, unit, group, doc, HS_PARAM_INT, offsetof(hs_params_t, field)}, rule}

static const entry_t TABLE[] = {
    D(rho, "kg/m^3", "environment", "air density rho", R_POS),
    D(T_static, "K", "environment", "static temperature T", R_POS),
    D(gamma_air, "-", "environment", "specific heat ratio of air gamma", R_POS),
    D(R_air, "J/(kg K)", "environment", "gas constant of air R", R_POS),
    D(g, "m/s^2", "environment", "gravitational acceleration g", R_NONNEG),
    D(mu_air, "Pa s", "environment", "dynamic viscosity of air (for the blade Reynolds number; not in Table 1)", R_POS),
    D(mass, "kg", "vehicle", "total mass m_V", R_POS),
    D(I_xx, "kg m^2", "vehicle", "inertia moment about x_b (A)", R_POS),
    D(I_yy, "kg m^2", "vehicle", "inertia moment about y_b (B)", R_POS),
    D(I_zz, "kg m^2", "vehicle", "inertia moment about z_b (C)", R_POS),
    D(I_yz, "kg m^2", "vehicle", "inertia product D = int(y z dm)", R_FINITE),
    D(I_xz, "kg m^2", "vehicle", "inertia product E = int(x z dm)", R_FINITE),
    D(I_xy, "kg m^2", "vehicle", "inertia product F = int(x y dm)", R_FINITE),
    D(x_fus, "m", "vehicle", "x of the fuselage aerodynamic centre wrt the CG", R_FINITE),
    D(y_fus, "m", "vehicle", "y of the fuselage aerodynamic centre wrt the CG", R_FINITE),
    D(z_fus, "m", "vehicle", "z of the fuselage aerodynamic centre wrt the CG", R_FINITE),
    D(theta_0_min, "rad", "actuators", "main-rotor collective lower limit", R_FINITE),
    D(theta_0_max, "rad", "actuators", "main-rotor collective upper limit", R_FINITE),
    D(theta_1c_min, "rad", "actuators", "lateral cyclic lower limit", R_FINITE),
    D(theta_1c_max, "rad", "actuators", "lateral cyclic upper limit", R_FINITE),
    D(theta_1s_min, "rad", "actuators", "longitudinal cyclic lower limit", R_FINITE),
    D(theta_1s_max, "rad", "actuators", "longitudinal cyclic upper limit", R_FINITE),
    D(theta_TR_min, "rad", "actuators", "tail-rotor collective lower limit", R_FINITE),
    D(theta_TR_max, "rad", "actuators", "tail-rotor collective upper limit", R_FINITE),
    D(theta_0_rate_max, "rad/s", "actuators", "main-rotor collective rate limit", R_POS),
    D(theta_1c_rate_max, "rad/s", "actuators", "lateral cyclic rate limit", R_POS),
    D(theta_1s_rate_max, "rad/s", "actuators", "longitudinal cyclic rate limit", R_POS),
    D(theta_TR_rate_max, "rad/s", "actuators", "tail-rotor collective rate limit", R_POS),
    D(actuator_bandwidth, "rad/s", "actuators", "servo bandwidth (not in Table 1)", R_POS),
    I(Gamma, "-", "main_rotor", "rotation direction Gamma: +1 CCW, -1 CW seen from above", R_SIGN),
    I(N_b, "-", "main_rotor", "number of blades N_b", R_BLADES),
    D(Omega_nom, "rad/s", "main_rotor", "nominal rotor speed Omega_MR100%", R_POS),
    D(R_rot, "m", "main_rotor", "rotor radius from the hub centre R_rot", R_POS),
    D(M_bl, "kg", "main_rotor", "blade mass outboard of the flap hinge M_bl", R_POS),
    D(K_S_beta, "N m/rad", "main_rotor", "flap hinge spring K_Sbeta", R_NONNEG),
    D(K_D_beta, "N m s/rad", "main_rotor", "flap hinge damper K_Dbeta", R_NONNEG),
    D(K_S_zeta, "N m/rad", "main_rotor", "lag hinge spring K_Szeta", R_NONNEG),
    D(K_D_zeta, "N m s/rad", "main_rotor", "lag hinge damper K_Dzeta", R_NONNEG),
    D(e_P, "m", "main_rotor", "hub centre to pitch hinge e_P", R_NONNEG),
    D(e_L, "m", "main_rotor", "pitch hinge to lag hinge e_L", R_NONNEG),
    D(e_F, "m", "main_rotor", "lag hinge to flap hinge e_F", R_NONNEG),
    D(r_c, "m", "main_rotor", "root cut-out from the flap hinge r_c", R_NONNEG),
    D(c_bl, "m", "main_rotor", "blade chord c_bl", R_POS),
    D(theta_wash, "rad", "main_rotor", "blade twist at the tip theta_wash", R_FINITE),
    D(y_G_bl, "m", "main_rotor", "blade CG from the flap hinge y_Gbl", R_POS),
    D(psi_PA, "rad", "main_rotor", "swashplate phase angle psi_PA", R_FINITE),
    D(beta_P, "rad", "main_rotor", "precone beta_P: the flap hinge is coned by it; the flap state and the hinge spring measure the deflection from it", R_FINITE),
    D(K_theta_beta, "-", "main_rotor", "pitch-flap coupling ratio K_theta_beta", R_FINITE),
    D(K_theta_zeta, "-", "main_rotor", "pitch-lag coupling ratio K_theta_zeta", R_FINITE),
    D(B_tip, "-", "main_rotor", "tip-loss factor B", R_FRACTION),
    D(x_H, "m", "main_rotor", "x of the hub wrt the CG", R_FINITE),
    D(y_H, "m", "main_rotor", "y of the hub wrt the CG", R_FINITE),
    D(z_H, "m", "main_rotor", "z of the hub wrt the CG (negative: above)", R_FINITE),
    I(N_b_TR, "-", "tail_rotor", "number of tail-rotor blades N_bTR", R_BLADES),
    D(Omega_TR_nom, "rad/s", "tail_rotor", "nominal tail-rotor speed Omega_TR100%", R_POS),
    D(R_TR, "m", "tail_rotor", "tail-rotor radius R_rotTR", R_POS),
    D(delta3_TR, "rad", "tail_rotor", "hinge skew angle delta_3TR", R_FINITE),
    D(theta_bias_TR, "rad", "tail_rotor", "preset collective pitch bias theta_biasTR", R_FINITE),
    D(dbeta0_dT_TR, "rad/N", "tail_rotor", "partial coning angle wrt thrust", R_FINITE),
    D(b_t1, "-", "tail_rotor", "tail blockage constant b_t1", R_NONNEG),
    D(v_bl, "m/s", "tail_rotor", "blockage transition velocity v_bl", R_POS),
    D(c_TR, "m", "tail_rotor", "tail-rotor blade chord c_TR", R_POS),
    D(B_TR, "-", "tail_rotor", "tail-rotor tip-loss factor B_TR", R_FRACTION),
    D(cl_alpha_TR, "1/rad", "tail_rotor", "tail-rotor lift-curve slope c_l(0,TR)", R_POS),
    D(CD_TR, "-", "tail_rotor", "tail-rotor mean profile drag coefficient CD_TR", R_NONNEG),
    D(x_TR, "m", "tail_rotor", "x of the tail-rotor hub wrt the CG", R_FINITE),
    D(y_TR, "m", "tail_rotor", "y of the tail-rotor hub wrt the CG", R_FINITE),
    D(z_TR, "m", "tail_rotor", "z of the tail-rotor hub wrt the CG", R_FINITE),
    D(P_max, "W", "engine", "maximum shaft power of the power-limited governor (not in Table 1)", R_POS),
    D(tau_p, "s", "engine", "shaft-power decay time constant after a failure tau_p (Eq. 71)", R_POS),
    D(tau_engine, "s", "engine", "engine power response time constant (not in Table 1)", R_POS),
    D(k_gov, "1/s", "engine", "governor gain (not in Table 1)", R_NONNEG),
    D(S_ref_fus, "m^2", "fuselage", "reference area S_refFus of the coefficient tables", R_POS),
    D(L_ref_fus, "m", "fuselage", "reference length L_refFus of the coefficient tables", R_POS),
    D(S_HT, "m^2", "tails", "horizontal-tail area (0: no tail, as in the paper's comparison)", R_NONNEG),
    D(x_HT, "m", "tails", "x of the horizontal-tail aerodynamic centre wrt the CG", R_FINITE),
    D(y_HT, "m", "tails", "y of the horizontal-tail aerodynamic centre wrt the CG", R_FINITE),
    D(z_HT, "m", "tails", "z of the horizontal-tail aerodynamic centre wrt the CG", R_FINITE),
    D(cl_alpha_HT, "1/rad", "tails", "horizontal-tail small-angle normal-force slope", R_NONNEG),
    D(S_VT, "m^2", "tails", "vertical-tail area (0: no fin)", R_NONNEG),
    D(x_VT, "m", "tails", "x of the vertical-tail aerodynamic centre wrt the CG", R_FINITE),
    D(y_VT, "m", "tails", "y of the vertical-tail aerodynamic centre wrt the CG", R_FINITE),
    D(z_VT, "m", "tails", "z of the vertical-tail aerodynamic centre wrt the CG", R_FINITE),
    D(cl_alpha_VT, "1/rad", "tails", "vertical-tail small-angle normal-force slope", R_NONNEG),
    D(cd0_tail, "-", "tails", "tail flat-plate drag at zero incidence", R_NONNEG),
    D(cd90_tail, "-", "tails", "tail flat-plate drag at 90 deg incidence", R_NONNEG),
    D(skid_x_front, "m", "ground", "x of the front skid ends wrt the CG", R_FINITE),
    D(skid_x_rear, "m", "ground", "x of the rear skid ends wrt the CG", R_FINITE),
    D(skid_y, "m", "ground", "half the lateral distance between the skids", R_NONNEG),
    D(skid_z, "m", "ground", "z of the skids wrt the CG (positive: below)", R_FINITE),
    D(k_skid, "N/m", "ground", "vertical stiffness per skid end", R_NONNEG),
    D(c_skid, "N s/m", "ground", "vertical damping per skid end", R_NONNEG),
    D(mu_skid, "-", "ground", "skid friction coefficient", R_NONNEG),
    D(v_slip_skid, "m/s", "ground", "friction regularisation velocity", R_POS),
    D(crash_speed, "m/s", "ground", "touchdown sink rate flagged as a crash", R_POS),
    I(tail_rotor_drive, "-", "engine", "1: a free-wheeling or power-limited main rotor also drives the tail rotor (its power loads the rotor-speed equation); 0: main-rotor power only (paper Eq. 72)", R_FLAG),
    D(I_hub, "kg m^2", "main_rotor", "inertia about the shaft of the rotating parts inboard of the blades (hub, grips, main gear, tail drive referred to the main shaft; 0 in the paper)", R_NONNEG),
    D(gamma_s, "rad", "main_rotor", "forward shaft tilt: hub axes turned nose-down about y_b (0 for the T-REX)", R_FINITE),
    D(i_HT, "rad", "tails", "horizontal-tail incidence, leading edge up", R_FINITE),
    D(i_VT, "rad", "tails", "vertical-tail incidence, positive: side force to starboard at zero sideslip", R_FINITE),
    D(cant_TR, "rad", "tail_rotor", "tail-rotor cant about x_b, positive: thrust tilted up (0 for the T-REX)", R_FINITE),
};
#undef D
#undef I

#define NTABLE ((int)(sizeof TABLE / sizeof TABLE[0]))

int hs_param_count(void) { return NTABLE; }

const hs_param_info_t *hs_param_info(int i)
{
    if (i < 0 || i >= NTABLE) return NULL;
    return &TABLE[i].info;
}

static double get_d(const hs_params_t *p, size_t off)
{
    double v;
    memcpy(&v, (const char *)p + off, sizeof v);
    return v;
}

static int get_i(const hs_params_t *p, size_t off)
{
    int v;
    memcpy(&v, (const char *)p + off, sizeof v);
    return v;
}

static int fail(char *msg, size_t n, const char *fmt, const char *name, double v)
{
    if (msg != NULL && n > 0) snprintf(msg, n, fmt, name, v);
    return HS_EPARAM;
}

/* Cholesky-style test: the symmetric 3x3 inertia matrix is positive definite
 * iff its leading principal minors are positive (Sylvester's criterion). */
static int inertia_pd(const double I[9])
{
    double m1 = I[0];
    double m2 = I[0] * I[4] - I[1] * I[3];
    double m3 = I[0] * (I[4] * I[8] - I[5] * I[7]) - I[1] * (I[3] * I[8] - I[5] * I[6])
              + I[2] * (I[3] * I[7] - I[4] * I[6]);
    return m1 > 0.0 && m2 > 0.0 && m3 > 0.0;
}

void hs_inertia_matrix(const hs_params_t *p, double I[9])
{
    I[0] = p->I_xx;  I[1] = -p->I_xy; I[2] = -p->I_xz;
    I[3] = -p->I_xy; I[4] = p->I_yy;  I[5] = -p->I_yz;
    I[6] = -p->I_xz; I[7] = -p->I_yz; I[8] = p->I_zz;
}

/* The blades' share of the vehicle's mass properties about the reference point O
 * (the vehicle CG of Table 1), with every blade at zero flap, lag and pitch (the
 * precone kept), averaged over the rotor azimuth.  A blade element at r from the
 * flap hinge lies at rho = r_H + s e(psi) + h z_HB with s = Delta_e + r cos beta_P,
 * h = -r sin beta_P and e(psi) a unit vector in the hub plane; the azimuth average
 * of e e^T is (I - z z^T) / 2 and of e is 0 (for N_b >= 3 the sum over the blades
 * is the average at every azimuth; for N_b = 2 the roll and pitch inertia of the
 * blades swings about it at 2/rev, which the dynamics sees through the blades'
 * actual positions).  First moment S = int rho dm, inertia J = int (rho.rho I -
 * rho rho^T) dm, both summed over the blades. */
static void blade_share(const hs_params_t *p, double S[3], double J[9])
{
    const double De = p->e_P + p->e_L + p->e_F, Rb = p->R_rot - De;
    const double M = p->M_bl, C0 = p->M_bl * p->y_G_bl, Ib = p->M_bl * Rb * Rb / 3.0;
    const double cb = cos(p->beta_P), sb = sin(p->beta_P), nb = (double)p->N_b;
    const double ss = M * De * De + 2.0 * De * C0 * cb + Ib * cb * cb;   /* int s^2 dm */
    const double h1 = -C0 * sb, hh = Ib * sb * sb;                       /* int h dm, int h^2 dm */
    /* in F_HB (body axes turned nose-down by the shaft tilt gamma_s: C = Ry(gamma_s)),
     * then turned back to body axes */
    const double cg = cos(p->gamma_s), sg = sin(p->gamma_s);
    const double C[9] = {cg, 0.0, sg, 0.0, 1.0, 0.0, -sg, 0.0, cg};
    const double rH[3] = {cg * p->x_H + sg * p->z_H, p->y_H, -sg * p->x_H + cg * p->z_H};
    double rr[9];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const int zi = i == 2, zj = j == 2;
            rr[3 * i + j] = M * rH[i] * rH[j] + h1 * (rH[i] * zj + zi * rH[j]) + hh * zi * zj
                          + 0.5 * ss * ((i == j) - zi * zj);
        }
    const double tr = rr[0] + rr[4] + rr[8];
    double Js[9], Ss[3];
    for (int i = 0; i < 9; ++i) Js[i] = nb * ((i % 4 == 0 ? tr : 0.0) - rr[i]);
    for (int i = 0; i < 3; ++i) Ss[i] = nb * (M * rH[i] + (i == 2 ? h1 : 0.0));
    for (int i = 0; i < 3; ++i) {   /* S = C^T Ss, J = C^T Js C */
        S[i] = C[i] * Ss[0] + C[3 + i] * Ss[1] + C[6 + i] * Ss[2];
        for (int j = 0; j < 3; ++j) {
            double v = 0.0;
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) v += C[3 * a + i] * Js[3 * a + b] * C[3 * b + j];
            J[3 * i + j] = v;
        }
    }
}

/* The body without the blades: mass, CG wrt O and inertia about O (and, for the
 * check, about its own CG). */
static void body_split(const hs_params_t *p, double *mB, double cB[3], double IB[9], double IBG[9])
{
    double S[3], J[9], I[9];
    blade_share(p, S, J);
    hs_inertia_matrix(p, I);
    *mB = p->mass - p->N_b * p->M_bl;
    const double inv = *mB > 0.0 ? 1.0 / *mB : 0.0;
    for (int i = 0; i < 3; ++i) cB[i] = -S[i] * inv;
    const double c2 = cB[0] * cB[0] + cB[1] * cB[1] + cB[2] * cB[2];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            IB[3 * i + j] = I[3 * i + j] - J[3 * i + j];
            IBG[3 * i + j] = IB[3 * i + j] - *mB * ((i == j) * c2 - cB[i] * cB[j]);
        }
}

int hs_params_validate(const hs_params_t *p, char *msg, size_t n)
{
    if (msg != NULL && n > 0) msg[0] = '\0';
    if (p == NULL) {
        if (msg != NULL && n > 0) snprintf(msg, n, "params is NULL");
        return HS_EINVAL;
    }
    for (int i = 0; i < NTABLE; ++i) {
        const entry_t *e = &TABLE[i];
        const char *name = e->info.name;
        if (e->info.kind == HS_PARAM_INT) {
            int v = get_i(p, e->info.offset);
            if (e->rule == R_SIGN && v != 1 && v != -1)
                return fail(msg, n, "parameter '%s' must be +1 (CCW) or -1 (CW) (got %g)", name, v);
            if (e->rule == R_BLADES && (v < 1 || v > HS_MAX_BLADES))
                return fail(msg, n, "parameter '%s' must be an integer in 1..8 (got %g)", name, v);
            if (e->rule == R_FLAG && v != 0 && v != 1)
                return fail(msg, n, "parameter '%s' must be 0 or 1 (got %g)", name, v);
            continue;
        }
        double v = get_d(p, e->info.offset);
        if (!isfinite(v))
            return fail(msg, n, "parameter '%s' must be finite (got %g)", name, v);
        switch (e->rule) {
        case R_POS:
            if (!(v > 0.0)) return fail(msg, n, "parameter '%s' must be > 0 (got %g)", name, v);
            break;
        case R_NONNEG:
            if (!(v >= 0.0)) return fail(msg, n, "parameter '%s' must be >= 0 (got %g)", name, v);
            break;
        case R_FRACTION:
            if (!(v > 0.0 && v <= 1.0))
                return fail(msg, n, "parameter '%s' must satisfy 0 < value <= 1 (got %g)", name, v);
            break;
        default:
            break;
        }
    }
    /* rules that tie parameters together */
    double I[9];
    hs_inertia_matrix(p, I);
    if (!inertia_pd(I)) {
        if (msg != NULL && n > 0)
            snprintf(msg, n, "parameters 'I_xx', 'I_yy', 'I_zz', 'I_xy', 'I_xz', 'I_yz': the inertia "
                     "matrix [[I_xx, -I_xy, -I_xz], [-I_xy, I_yy, -I_yz], [-I_xz, -I_yz, I_zz]] "
                     "must be positive definite");
        return HS_EPARAM;
    }
    double delta_e = p->e_P + p->e_L + p->e_F;
    if (!(p->R_rot > delta_e))
        return fail(msg, n, "parameter '%s' must exceed the flap-hinge offset e_P + e_L + e_F = %g m",
                    "R_rot", delta_e);
    double R_bl = p->R_rot - delta_e;
    if (!(p->y_G_bl <= R_bl))
        return fail(msg, n, "parameter '%s' must not exceed the blade radius R_rot - e_P - e_L - e_F = %g m",
                    "y_G_bl", R_bl);
    if (!(p->r_c < p->B_tip * R_bl))
        return fail(msg, n, "parameter '%s' must be below the tip-loss radius B_tip * R_bl = %g m",
                    "r_c", p->B_tip * R_bl);
    {   /* the body without the blades must be a rigid body */
        double mB, cB[3], IB[9], IBG[9];
        body_split(p, &mB, cB, IB, IBG);
        if (!(mB > 0.0))
            return fail(msg, n, "parameter '%s' must exceed the blades' mass N_b M_bl = %g kg",
                        "mass", p->N_b * p->M_bl);
        if (!inertia_pd(IBG)) {
            if (msg != NULL && n > 0)
                snprintf(msg, n, "parameters 'I_xx', 'I_yy', 'I_zz' (with 'N_b', 'M_bl'): the inertia of "
                         "the body without the blades (vehicle inertia minus the blades' share at zero "
                         "flap and lag) must be positive definite (vehicle I_xx, I_yy, I_zz = %g, %g, %g; "
                         "blades' share %g, %g, %g kg m^2)", p->I_xx, p->I_yy, p->I_zz,
                         p->I_xx - IB[0], p->I_yy - IB[4], p->I_zz - IB[8]);
            return HS_EPARAM;
        }
    }
    const struct { const char *name; double lo, hi; } lim[] = {
        {"theta_0_max", p->theta_0_min, p->theta_0_max},
        {"theta_1c_max", p->theta_1c_min, p->theta_1c_max},
        {"theta_1s_max", p->theta_1s_min, p->theta_1s_max},
        {"theta_TR_max", p->theta_TR_min, p->theta_TR_max},
    };
    for (size_t k = 0; k < sizeof lim / sizeof lim[0]; ++k)
        if (!(lim[k].hi > lim[k].lo))
            return fail(msg, n, "parameter '%s' must exceed the matching _min limit (%g rad)",
                        lim[k].name, lim[k].lo);
    return HS_OK;
}

int hs_derive(const hs_params_t *p, hs_derived_t *d)
{
    const double pi = 3.14159265358979323846;
    memset(d, 0, sizeof *d);
    d->Delta_e = p->e_P + p->e_L + p->e_F;
    d->R_bl = p->R_rot - d->Delta_e;
    d->C0 = p->M_bl * p->y_G_bl;
    d->I_beta = p->M_bl * d->R_bl * d->R_bl / 3.0;
    /* inertia about the shaft of the blade outboard of the flap hinge (the
     * inboard part is neglected, Section 3.1): int (Delta_e + r)^2 dm */
    d->I_b = p->M_bl * d->Delta_e * d->Delta_e + 2.0 * d->Delta_e * d->C0 + d->I_beta;
    d->gear_ratio = p->Omega_TR_nom / p->Omega_nom;
    d->sigma = p->N_b * p->c_bl / (pi * p->R_rot);
    d->sigma_TR = p->N_b_TR * p->c_TR / (pi * p->R_TR);
    d->speed_of_sound = sqrt(p->gamma_air * p->R_air * p->T_static);
    hs_inertia_matrix(p, d->inertia);
    /* inverse through the LAPACKE solve (I X = Id), the same path trim uses */
    double A[9];
    memcpy(A, d->inertia, sizeof A);
    for (int i = 0; i < 9; ++i) d->inertia_inv[i] = (i % 4 == 0) ? 1.0 : 0.0;
    int st = hs_linalg_solve(3, 3, A, d->inertia_inv);
    if (st != HS_OK) return st;
    /* The paper's step, 1/24 revolution, unless the free rotor's hub-lag mode
     * needs a finer one.  With the rotor free (engine off or power-limited) the
     * lag dampers couple the blades' collective lag to the hub in a fast, heavily
     * damped mode: for the hub angle phi and the collective lag zeta the mass
     * matrix is [[I_hub + N_b I_b, N_b (a S_L + I_L)], [., N_b I_L]] (a = e_P + e_L
     * the lag hinge's radius, S_L = e_F M_bl + C0 and I_L = e_F^2 M_bl + 2 e_F C0 +
     * I_beta the blade's first and second moments about the lag hinge), so
     * lambda = -N_b K_D_zeta / (N_b I_L - (N_b (a S_L + I_L))^2 / (I_hub + N_b I_b)).
     * RK4 is stable for lambda dt > -2.78 on the real axis; the step is cut to
     * 1/(24 k) revolution with the smallest k giving |lambda| dt <= 2 (the T-REX:
     * -1040 1/s, |lambda| dt = 1.93, k = 1; four blades: k = 2). */
    {
        const double a = p->e_P + p->e_L;
        const double S_L = p->e_F * p->M_bl + d->C0;
        const double I_L = p->e_F * p->e_F * p->M_bl + 2.0 * p->e_F * d->C0 + d->I_beta;
        const double M11 = p->I_hub + p->N_b * d->I_b, M12 = p->N_b * (a * S_L + I_L);
        const double schur = p->N_b * I_L - (M11 > 0.0 ? M12 * M12 / M11 : 0.0);
        const double dt24 = 2.0 * pi / (24.0 * p->Omega_nom);
        double k = 1.0;
        d->lambda_hub_lag = (schur > 0.0) ? -p->N_b * p->K_D_zeta / schur : 0.0;
        if (d->lambda_hub_lag < 0.0) {
            k = ceil(-d->lambda_hub_lag * dt24 / 2.0);
            if (k < 1.0) k = 1.0;
            if (k > 64.0) k = 64.0;   /* I_hub ~ 0: a smaller step is the caller's choice */
        }
        d->dt_default = dt24 / k;
    }
    d->nx = HS_NX(p->N_b);
    double IBG[9];
    body_split(p, &d->mass_body, d->c_body, d->inertia_body, IBG);
    return HS_OK;
}

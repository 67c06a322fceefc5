/* coupled_body_lanes.inc - the body's share of the coupled linear system
 * A z = b of main_rotor.c, for many vehicles at once (lanes.h,
 * hs_cbody_lanes_t), included by lanes.c once per instruction set with
 *   HS_KATTR  the function attribute (a target() attribute, or empty)
 *   HS_KSUF   the suffix of this variant's function names
 *
 * Added to the blades' shares (coupled_blades_lanes.inc), entry by entry in
 * the order of one vehicle's code: the Newton-Euler rows of the body without
 * its blades (mass, first moment c_B, inertia; the other components' loads,
 * gravity and the velocity terms), the rotor's aerodynamic force and hub
 * moment, the rotor-azimuth row (aerodynamic torque, drive torque, the hub's
 * inertia I_hub and its relative angular momentum), the weight's moments of
 * the whole vehicle about O and of each blade about the hub; then the rows
 * replaced by known accelerations (a governed rotor: Omega_dot = 0; a held
 * body, or one that does not feel the rotor: its accelerations given).
 * The single vehicle runs this same code with one lane (main_rotor.c,
 * cbody_one), the batch's blocks with a lane a vehicle (cbody_lanes).
 * Each entry is its own loop across the vehicles, which the compiler
 * vectorises. */
#define HS_KCAT2(a, b) a##b
#define HS_KCAT(a, b) HS_KCAT2(a, b)
#define HS_KFN(f) HS_KCAT(f, HS_KSUF)
#if defined(__GNUC__) || defined(__clang__)
#define HS_CBY_INLINE static inline __attribute__((always_inline)) HS_KATTR
#else
#define HS_CBY_INLINE static inline HS_KATTR
#endif

/* a[j] += v, j < na */
HS_CBY_INLINE void HS_KFN(cby_addc)(int na, double *restrict a, double v)
{
    for (int j = 0; j < na; ++j) a[j] += v;
}

/* lanes j < na: inputs at in[r ldi + j], blade k's kinematics rows at
 * kin[r ld + k kst + j], entries sA apart (constants in cbody_one) */
HS_CBY_INLINE void HS_KFN(cbody_body)(const hs_cbody_lanes_t *c, const int na, const int nb,
                                      const size_t ldi, const size_t ld, const size_t kst,
                                      const size_t sA)
{
    const int n = 7 + 2 * nb;
    const double mB = c->mB, mass = c->mass, Ih = c->I_hub, G = c->G;
    const double Mbl = c->M_bl, C0 = c->C0;
    const double cB0 = c->cB[0], cB1 = c->cB[1], cB2 = c->cB[2];
    const double rH0 = c->rH[0], rH1 = c->rH[1], rH2 = c->rH[2];
    double IB[9];
    for (int i = 0; i < 9; ++i) IB[i] = c->IB[i];
    double *const A = c->A, *const z = c->z;
    const double *const in = c->in;
#define IN(r) (in + (size_t)(r) * ldi)
#define AP(i, e) (A + (size_t)((i) * n + (e)) * sA)
#define ZP(i) (z + (size_t)(i) * sA)
    /* the body's own entries (constants; e_i x c_B: column i of omega_dot x c_B) */
    for (int i = 0; i < 3; ++i) {
        const double e[3] = {i == 0, i == 1, i == 2};
        const double ec[3] = {e[1] * cB2 - e[2] * cB1, e[2] * cB0 - e[0] * cB2,
                              e[0] * cB1 - e[1] * cB0};
        HS_KFN(cby_addc)(na, AP(i, i), mB);
        for (int j = 0; j < 3; ++j) {
            HS_KFN(cby_addc)(na, AP(j, 3 + i), mB * ec[j]);
            HS_KFN(cby_addc)(na, AP(3 + j, i), -mB * ec[j]);   /* c_B x e_i = -(e_i x c_B) */
            HS_KFN(cby_addc)(na, AP(3 + i, 3 + j), IB[3 * i + j]);
        }
    }
    /* the right-hand sides: F_o + m g - m_B (omega x V + omega x (omega x c_B)),
     * M_o - omega x I_B omega - m_B c_B x (omega x V) (frames.h's products) */
    {
        const double *restrict o0 = IN(HS_CBI_OM), *restrict o1 = IN(HS_CBI_OM + 1);
        const double *restrict o2 = IN(HS_CBI_OM + 2);
        const double *restrict V0 = IN(HS_CBI_V), *restrict V1 = IN(HS_CBI_V + 1);
        const double *restrict V2 = IN(HS_CBI_V + 2);
        double *restrict z0 = ZP(0), *restrict z1 = ZP(1), *restrict z2 = ZP(2);
        double *restrict z3 = ZP(3), *restrict z4 = ZP(4), *restrict z5 = ZP(5);
        for (int j = 0; j < na; ++j) {
            const double w0 = o0[j], w1 = o1[j], w2 = o2[j];
            const double wV[3] = {w1 * V2[j] - w2 * V1[j], w2 * V0[j] - w0 * V2[j],
                                  w0 * V1[j] - w1 * V0[j]};
            const double wc[3] = {w1 * cB2 - w2 * cB1, w2 * cB0 - w0 * cB2, w0 * cB1 - w1 * cB0};
            const double wwc[3] = {w1 * wc[2] - w2 * wc[1], w2 * wc[0] - w0 * wc[2],
                                   w0 * wc[1] - w1 * wc[0]};
            const double IBw[3] = {IB[0] * w0 + IB[1] * w1 + IB[2] * w2,
                                   IB[3] * w0 + IB[4] * w1 + IB[5] * w2,
                                   IB[6] * w0 + IB[7] * w1 + IB[8] * w2};
            const double wIBw[3] = {w1 * IBw[2] - w2 * IBw[1], w2 * IBw[0] - w0 * IBw[2],
                                    w0 * IBw[1] - w1 * IBw[0]};
            const double cwV[3] = {cB1 * wV[2] - cB2 * wV[1], cB2 * wV[0] - cB0 * wV[2],
                                   cB0 * wV[1] - cB1 * wV[0]};
            z0[j] += IN(HS_CBI_FO)[j] + mass * IN(HS_CBI_G)[j] - mB * (wV[0] + wwc[0]);
            z3[j] += IN(HS_CBI_MO)[j] - wIBw[0] - mB * cwV[0];
            z1[j] += IN(HS_CBI_FO + 1)[j] + mass * IN(HS_CBI_G + 1)[j] - mB * (wV[1] + wwc[1]);
            z4[j] += IN(HS_CBI_MO + 1)[j] - wIBw[1] - mB * cwV[1];
            z2[j] += IN(HS_CBI_FO + 2)[j] + mass * IN(HS_CBI_G + 2)[j] - mB * (wV[2] + wwc[2]);
            z5[j] += IN(HS_CBI_MO + 2)[j] - wIBw[2] - mB * cwV[2];
        }
    }
    if (c->loads_on) {   /* the rotor's aerodynamic force, its moment about O */
        const double *restrict F0 = IN(HS_CBI_FA), *restrict F1 = IN(HS_CBI_FA + 1);
        const double *restrict F2 = IN(HS_CBI_FA + 2);
        double *restrict z0 = ZP(0), *restrict z1 = ZP(1), *restrict z2 = ZP(2);
        double *restrict z3 = ZP(3), *restrict z4 = ZP(4), *restrict z5 = ZP(5);
        for (int j = 0; j < na; ++j) {
            const double t0 = rH1 * F2[j] - rH2 * F1[j], t1 = rH2 * F0[j] - rH0 * F2[j];
            const double t2 = rH0 * F1[j] - rH1 * F0[j];
            z0[j] += F0[j];
            z3[j] += IN(HS_CBI_MAH)[j] + t0;
            z1[j] += F1[j];
            z4[j] += IN(HS_CBI_MAH + 1)[j] + t1;
            z2[j] += F2[j];
            z5[j] += IN(HS_CBI_MAH + 2)[j] + t2;
        }
    }
    /* rotor azimuth: aerodynamic torque (Q_psi = -torque), drive, weight; the
     * hub's relative angular momentum -Gamma I_hub Omega z_HB */
    {
        double *restrict z6 = ZP(HS_CB_Z_OMEGA), *restrict z3 = ZP(3), *restrict z4 = ZP(4);
        const double *restrict o0 = IN(HS_CBI_OM), *restrict o1 = IN(HS_CBI_OM + 1);
        for (int j = 0; j < na; ++j) z6[j] += -IN(HS_CBI_TORQUE)[j] + IN(HS_CBI_QDRIVE)[j];
        HS_KFN(cby_addc)(na, AP(HS_CB_Z_OMEGA, HS_CB_Z_OMEGA), Ih);
        HS_KFN(cby_addc)(na, AP(HS_CB_Z_OMEGA, 5), -G * Ih);
        HS_KFN(cby_addc)(na, AP(5, HS_CB_Z_OMEGA), -G * Ih);
        for (int j = 0; j < na; ++j) z3[j] -= o1[j] * (-G * Ih * IN(HS_CBI_OMEGA)[j]);
        for (int j = 0; j < na; ++j) z4[j] += o0[j] * (-G * Ih * IN(HS_CBI_OMEGA)[j]);
    }
    /* weight: the first moment of the whole vehicle about O (S), and of each
     * blade about the hub for the rotor azimuth */
    {
        enum { CH = HS_LANE_VEHICLES };
        double S0[CH], S1[CH], S2[CH];
        const double *restrict g0 = IN(HS_CBI_G), *restrict g1 = IN(HS_CBI_G + 1);
        const double *restrict g2 = IN(HS_CBI_G + 2);
        double *restrict z6 = ZP(HS_CB_Z_OMEGA);
        for (int j = 0; j < na; ++j) {
            S0[j] = mB * cB0;
            S1[j] = mB * cB1;
            S2[j] = mB * cB2;
        }
        for (int k = 0; k < nb; ++k) {
            const double *restrict P0 = c->kin + (size_t)k * kst, *restrict P1 = P0 + 3 * ld;
            for (int j = 0; j < na; ++j) {
                const double Sh0 = Mbl * P0[j] + C0 * P1[j];
                const double Sh1 = Mbl * P0[ld + j] + C0 * P1[ld + j];
                const double Sh2 = Mbl * P0[2 * ld + j] + C0 * P1[2 * ld + j];
                S0[j] += Sh0 + Mbl * rH0;
                S1[j] += Sh1 + Mbl * rH1;
                S2[j] += Sh2 + Mbl * rH2;
                const double Sg2 = Sh0 * g1[j] - Sh1 * g0[j];
                z6[j] += -G * Sg2;
            }
        }
        double *restrict z3 = ZP(3), *restrict z4 = ZP(4), *restrict z5 = ZP(5);
        for (int j = 0; j < na; ++j) {
            z3[j] += S1[j] * g2[j] - S2[j] * g1[j];
            z4[j] += S2[j] * g0[j] - S0[j] * g2[j];
            z5[j] += S0[j] * g1[j] - S1[j] * g0[j];
        }
    }
    /* the rotor row before it is replaced: the drive torque it takes, for the
     * loads (one vehicle) */
    if (c->rot_row != NULL) {
        for (int e = 0; e < n; ++e) c->rot_row[e] = AP(HS_CB_Z_OMEGA, e)[0];
        c->rot_row[n] = ZP(HS_CB_Z_OMEGA)[0] - IN(HS_CBI_QDRIVE)[0];
    }
    /* rows replaced by known accelerations: governed, the relative rotor speed
     * held (lanes whose rotor is not free) */
    {
        const double *restrict fr = IN(HS_CBI_FREE);
        for (int e = 0; e < n; ++e) {
            double *restrict a = AP(HS_CB_Z_OMEGA, e);
            const double one = e == HS_CB_Z_OMEGA ? 1.0 : 0.0;
            for (int j = 0; j < na; ++j) a[j] = fr[j] != 0.0 ? a[j] : one;
        }
        double *restrict z6 = ZP(HS_CB_Z_OMEGA);
        for (int j = 0; j < na; ++j) z6[j] = fr[j] != 0.0 ? z6[j] : 0.0;
    }
    if (c->held) {   /* held body, or a body that does not feel the rotor */
        for (int i = 0; i < 6; ++i) {
            for (int e = 0; e < n; ++e) {
                double *restrict a = AP(i, e);
                const double one = e == i ? 1.0 : 0.0;
                for (int j = 0; j < na; ++j) a[j] = one;
            }
            double *restrict zi = ZP(i);
            const double *restrict ab = IN(HS_CBI_AB + i);
            for (int j = 0; j < na; ++j) zi[j] = ab[j];
        }
    }
#undef IN
#undef AP
#undef ZP
}

/* a full block with the batch's strides, and two blades: constants (as
 * cb_lanes) */
static HS_KATTR void HS_KFN(cbody_lanes)(const hs_cbody_lanes_t *c)
{
    const size_t L = HS_LANE_VEHICLES;
    const int full = c->na == HS_LANE_VEHICLES && c->ldi == L && c->ld == HS_FL_LANES_CAP
                     && c->kst == L && c->sA == L;
    if (full && c->nb == 2)
        HS_KFN(cbody_body)(c, HS_LANE_VEHICLES, 2, L, HS_FL_LANES_CAP, L, L);
    else if (full)
        HS_KFN(cbody_body)(c, HS_LANE_VEHICLES, c->nb, L, HS_FL_LANES_CAP, L, L);
    else
        HS_KFN(cbody_body)(c, c->na, c->nb, c->ldi, c->ld, c->kst, c->sA);
}

/* one vehicle (the single-vehicle derivative), the same expressions: inputs
 * contiguous, blade k in lane k, A and z contiguous */
static HS_KATTR void HS_KFN(cbody_one)(const hs_cbody_lanes_t *c)
{
    HS_KFN(cbody_body)(c, 1, c->nb, 1, HS_FL_LANES_ONE, 1, 1);
}

#undef HS_CBY_INLINE
#undef HS_KFN
#undef HS_KCAT
#undef HS_KCAT2

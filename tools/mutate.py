#!/usr/bin/env python3
"""Curated mutation testing of helisim: plant one plausible bug at a time and
check that the test suite notices.

Each mutation below is a one-line bug a real change could bring in (a sign, a
dropped term, swapped indices, a wrong frame, an off-by-one in a table, a
blade count or rotation direction hard-coded).  For each one the tool copies
the tracked tree to a temporary folder, applies the mutation (the ``find``
text must occur exactly once in the file, so a stale entry is an error, not a
silent pass), builds and installs the mutated package into a private folder
(``pip install --target``, with the build requirements of the current
environment: run it from the project's venv after ``pip install meson
meson-python ninja patchelf``), and runs the tests that the mutation's file
needs against it.  A mutation is *killed* when a test fails, *survived* when
all pass, *stillborn* when it does not build, *untested* when no test of its
selection ran (all skipped: an optional dependency such as gymnasium is
missing) or the mutated code needs a CPU feature this machine lacks (the
AVX-512 kernel's own lines, ``cpu=`` below); the last three make the run
fail.

Usage::

    python tools/mutate.py                 # all mutations, table on stdout
    python tools/mutate.py --only rb-gravity-sign tr-torque-sign
    python tools/mutate.py --check         # every mutation still applies (fast; run by the tests)
    python tools/mutate.py --list
    python tools/mutate.py --json out.json

The full run (63 mutations) takes about 30-35 minutes on a 2-core machine
(10-40 s a mutation: 5-10 s to build, the rest for its test selection; the
environments' mutations need gymnasium, the ``rl`` extra, or they come out
*untested*).
Equivalent mutations (no observable change) are listed in EQUIVALENT with
the reason; they are not run.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Mutation:
    id: str
    file: str
    find: str
    replace: str
    what: str
    tests: tuple[str, ...] = field(default_factory=tuple)
    # a CPU feature (a /proc/cpuinfo flag) the mutated code needs to run at all:
    # on a CPU without it the mutation is *untested*, not survived
    cpu: str = ""


# the /proc/cpuinfo flags the vector kernels test for (csrc/lanes.c, hs_kernel_available)
KERNEL_CPU_FLAGS = frozenset({"avx2", "avx512f", "avx512dq", "avx512vl"})


def cpu_flags() -> set[str]:
    """The CPU's feature flags from /proc/cpuinfo (empty where there is none)."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return set()
    m = re.search(r"^flags\s*:\s*(.*)$", text, re.M)
    return set(m.group(1).split()) if m else set()


# Test selections by component (paths relative to the repository root).
T_ROTOR = ("tests/test_main_rotor.py", "tests/test_physics_cross_checks.py", "tests/test_trim.py")
T_RB = ("tests/test_rigid_body.py", "tests/test_vehicle.py")
T_INFLOW = ("tests/test_inflow.py", "tests/test_dynamic_inflow.py", "tests/test_trim.py")
T_TR = ("tests/test_tail_rotor.py", "tests/test_trim.py")
T_FUS = ("tests/test_fuselage.py", "tests/test_trim.py")
T_TAIL = ("tests/test_empennage.py", "tests/test_physics_cross_checks.py")
T_GROUND = ("tests/test_ground.py",)
T_TURB = ("tests/test_turbulence.py",)
T_ACT = ("tests/test_vehicle.py", "tests/test_inputs.py")
T_AF = ("tests/test_airfoil.py", "tests/test_main_rotor.py")
T_RBODY = ("tests/test_rotor_body.py", "tests/test_vehicle.py")
T_PY = ("tests/test_trim.py", "tests/test_simulate_cli.py", "tests/test_inputs.py")
# the generated flap-lag terms: physical tests only (tests/test_generated.py and
# tests/test_flaplag_derivation.py compare the C text / its output with the
# generator and would kill any edit for a non-physical reason)
T_FLAPLAG = ("tests/test_main_rotor.py", "tests/test_physics_cross_checks.py",
             "tests/test_rotor_body.py")
T_BATCH = ("tests/test_batch.py",)
# (the two SB3 training runs check the adapter and the example, not the envs'
# physics or contract, and take most of the file's time with SB3 installed)
T_ENVS = ("tests/test_envs.py",
          "--deselect=tests/test_envs.py::test_sb3_adapter_vecenv_checks_and_short_training",
          "--deselect=tests/test_envs.py::test_train_autorotation_example_runs_end_to_end")

MUTATIONS: tuple[Mutation, ...] = (
    # ---------------------------------------------------------------- rigid body
    Mutation("rb-gravity-sign", "csrc/rigid_body.c",
             "xdot[HS_W] = -(om[0] * v - om[1] * u) + g * T[8]",
             "xdot[HS_W] = -(om[0] * v - om[1] * u) - g * T[8]",
             "gravity sign in the heave equation (Eq. 2)", T_RB),
    Mutation("rb-coriolis-v", "csrc/rigid_body.c",
             "xdot[HS_V] = -(om[2] * u - om[0] * w)",
             "xdot[HS_V] = -(om[2] * u + om[0] * w)",
             "sign of one omega x V term in the sway equation", T_RB),
    Mutation("rb-gyro-dropped", "csrc/rigid_body.c",
             "rhs[1] = M_b[1] - wxh[1];",
             "rhs[1] = M_b[1];",
             "gyroscopic term omega x I omega dropped in pitch (Eq. 3)", T_RB),
    Mutation("rb-euler-psi", "csrc/frames.c",
             "E[6] = 0.0; E[7] = sf / ct;  E[8] = cf / ct;",
             "E[6] = 0.0; E[7] = sf / ct;  E[8] = cf;",
             "yaw-rate kinematics missing 1/cos(theta) (Eq. 4)", T_RB),
    Mutation("rb-Tob-swap", "csrc/frames.c",
             "T[6] = -st;     T[7] = ct * sf;                T[8] = ct * cf;",
             "T[6] = -st;     T[7] = ct * cf;                T[8] = ct * sf;",
             "roll terms swapped in the gravity row of T_ob (Eq. 5)", T_RB),
    # ----------------------------------------------------------------- actuators
    Mutation("act-rate-unclipped", "csrc/actuators.c",
             "xdot_act[i] = clip(v, -rate[i], rate[i]);",
             "xdot_act[i] = clip(v, -1e3 * rate[i], 1e3 * rate[i]);",
             "actuator rate limit not applied", T_ACT),
    Mutation("act-wrong-limit", "csrc/actuators.c",
             "const double c = clip(cmd[i], lo[i], hi[i]);",
             "const double c = clip(cmd[i], lo[i], hi[i > 0 ? i - 1 : 0]);",
             "position limit of the neighbouring channel (off by one)", T_ACT),
    # ------------------------------------------------------------------ fuselage
    Mutation("fus-moment-transfer", "csrc/fuselage.h",
             "const double M1 = qsl * c[4] + (r[2] * F0 - r[0] * F2);",
             "const double M1 = qsl * c[4];",
             "fuselage pitching moment not transferred to the CG", T_FUS),
    Mutation("fus-table-offbyone", "csrc/fuselage.h",
             "const size_t o1 = o0 + na;",
             "const size_t o1 = o0 + na + 1;",
             "fuselage table: wrong neighbouring row in beta (off by one)", T_FUS),
    Mutation("fus-beta-sign", "csrc/fuselage.h",
             "const double beta = hs_lm_atan2(va1, sqrt(uw2));",
             "const double beta = hs_lm_atan2(-va1, sqrt(uw2));",
             "sideslip sign flipped in the fuselage table lookup", T_FUS),
    Mutation("fus-dynamic-pressure", "csrc/fuselage.h",
             "const double qs = kq * v2;",
             "const double qs = 2.0 * kq * v2;",
             "fuselage dynamic pressure without the 1/2 (Eqs. 82-83)", T_FUS),
    # ------------------------------------------------------------------- airfoil
    Mutation("af-interp-offbyone", "csrc/airfoil.c",
             "return (1.0 - f) * row[i] + f * row[i + 1];",
             "return (1.0 - f) * row[i] + f * row[i];",
             "airfoil table: no interpolation to the next alpha", T_AF),
    Mutation("af-re-row", "csrc/airfoil.c",
             "const size_t o1 = (n_re > 1) ? o0 + n_alpha : o0;",
             "const size_t o1 = o0;",
             "airfoil table: Reynolds-number interpolation dropped", T_AF),
    Mutation("af-wrap", "csrc/airfoil.c",
             "        a -= HS_AF_TWO_PI;",
             "        a -= HS_AF_PI;",
             "angle of attack wrapped by pi instead of 2 pi", T_AF),
    # ----------------------------------------------------------------- empennage
    Mutation("tail-vt-normal", "csrc/model.c",
             "{-sin(p->i_VT), cos(p->i_VT), 0.0},",
             "{sin(p->i_VT), 0.0, cos(p->i_VT)},",
             "vertical tail given the horizontal tail's normal", T_TAIL),
    Mutation("tail-rate-term", "csrc/empennage.c",
             "V_air_b[1] + w[2] * r[0] - w[0] * r[2],",
             "V_air_b[1] - w[2] * r[0] - w[0] * r[2],",
             "sign of the yaw-rate velocity at the tail (fin damping)", T_TAIL),
    Mutation("tail-cn-sign", "csrc/empennage.c",
             "b * s->cd90 * sa * fabs(sa);",
             "b * s->cd90 * sa * sa;",
             "flat-plate normal force loses its sign at negative incidence", T_TAIL),
    Mutation("tail-friction-2x", "csrc/empennage.c",
             "const double kf = 0.5 * rho * s->S * s->cd0 * Vmag;",
             "const double kf = rho * s->S * s->cd0 * Vmag;",
             "tail skin friction without the 1/2 of the dynamic pressure", T_TAIL),
    # -------------------------------------------------------------------- ground
    Mutation("gnd-damper-sign", "csrc/ground.c",
             "double N = g->k * d + g->c * d_dot;",
             "double N = g->k * d - g->c * d_dot;",
             "skid damper sign flipped (energy injected at touchdown)", T_GROUND),
    Mutation("gnd-friction-frame", "csrc/ground.c",
             "const double Fo[3] = {f * vo[0], f * vo[1], -N};",
             "const double Fo[3] = {f * vb[0], f * vb[1], -N};",
             "skid friction from the body-axis velocity instead of F_o (wrong frame)", T_GROUND),
    Mutation("gnd-moment-dropped", "csrc/ground.c",
             "out->M_b[j] += M[j];",
             "out->M_b[j] += 0.0 * M[j];",
             "skid contact moment about the CG dropped", T_GROUND),
    # ---------------------------------------------------------------- turbulence
    Mutation("turb-sigma-w", "csrc/turbulence.c",
             "const double sig_w = 0.1 * W20;",
             "const double sig_w = 0.01 * W20;",
             "Dryden low-altitude vertical intensity 10x too small (MIL-F-8785C)", T_TURB),
    Mutation("turb-scale-swap", "csrc/turbulence.c",
             "L[0] = L_uv; L[1] = L_uv; L[2] = h;",
             "L[0] = L_uv; L[1] = h; L[2] = h;",
             "Dryden lateral scale length given the vertical one", T_TURB),
    Mutation("turb-transition", "csrc/turbulence.c",
             "const double z1 = e * (z[0] + k * z[1]);",
             "const double z1 = e * z[0];",
             "Dryden second-order transition loses its coupling term", T_TURB),
    Mutation("turb-gust-lateral", "csrc/turbulence.c",
             "gust[1] = d->sigma[1] * (HS_DRYDEN_C1 * s[1] + HS_DRYDEN_C2 * s[2]);",
             "gust[1] = d->sigma[1] * (HS_DRYDEN_C1 * s[1] + HS_DRYDEN_C1 * s[2]);",
             "Dryden lateral filter with the wrong numerator coefficient", T_TURB),
    # ---------------------------------------------------------------- main rotor
    Mutation("mr-omegadot-lag", "csrc/coupled_blades_lanes.inc",
             "for (int j = 0; j < na; ++j) a2[j] = g2[j];",
             "for (int j = 0; j < na; ++j) a2[j] = col == 6 ? 0.0 : g2[j];",
             "rotor acceleration dropped from the lag equations", T_ROTOR + T_RBODY),
    Mutation("mr-hub-inertia-dropped", "csrc/coupled_body_lanes.inc",
             "HS_KFN(cby_addc)(na, AP(HS_CB_Z_OMEGA, HS_CB_Z_OMEGA), Ih);",
             "HS_KFN(cby_addc)(na, AP(HS_CB_Z_OMEGA, HS_CB_Z_OMEGA), 0.0);",
             "hub inertia left out of the rotor-speed equation", T_RBODY),
    Mutation("mr-body-mass-halved", "csrc/coupled_body_lanes.inc",
             "HS_KFN(cby_addc)(na, AP(i, i), mB);",
             "HS_KFN(cby_addc)(na, AP(i, i), 0.5 * mB);",
             "half the body's mass in the translational rows of the coupled system",
             T_RBODY),
    Mutation("mr-governed-row-swapped", "csrc/coupled_body_lanes.inc",
             "for (int j = 0; j < na; ++j) a[j] = fr[j] != 0.0 ? a[j] : one;",
             "for (int j = 0; j < na; ++j) a[j] = fr[j] == 0.0 ? a[j] : one;",
             "the rotor row held where the rotor is free and free where it is governed",
             T_RBODY),
    Mutation("mr-shaft-rate-dropped", "csrc/coupled_blades_lanes.inc",
             "HS_CB_ACC(f, a, -G * Lc[5 * ld + j]);",
             "HS_CB_ACC(f, a, col == 5 ? 0.0 : -G * Lc[5 * ld + j]);",
             "body yaw acceleration left out of the rotor's angular momentum (old Eq. 70)", T_RBODY),
    Mutation("mr-shaft-tilt-ignored", "csrc/main_rotor.c",
             "m->shaft_tilted = m->p.gamma_s != 0.0;",
             "m->shaft_tilted = 0;",
             "a tilted shaft's rotor taken as untilted (its frame turned only for the body data)",
             ("tests/test_bo105.py",) + T_RBODY),
    Mutation("rl-lag-gravity-moments-swapped", "csrc/rotor_loads_lanes.inc",
             "const double Qgb = C0 * gdb, Qgz = M * gz0 + C0 * gz1;",
             "const double Qgb = C0 * gdb, Qgz = M * gz1 + C0 * gz0;",
             "the lag's generalized gravity force with the blade's mass and first moment swapped",
             T_ROTOR + T_RBODY),
    Mutation("rl-flap-spring-precone", "csrc/rotor_loads_lanes.inc",
             "q0[j] = Qba[j] + Qgb - KDb * bd[j] - KSb * (beta[j] - bP);",
             "q0[j] = Qba[j] + Qgb - KDb * bd[j] - KSb * (beta[j] + bP);",
             "the flap hinge spring at rest at minus the precone, not at the precone",
             T_ROTOR + T_RBODY),
    Mutation("cb-lag-rate-swap", "csrc/coupled_blades_lanes.inc",
             "b[j] = q[ld + j] - fl[5 * ld + j] * q[2 * ld + j] - fl[7 * ld + j];",
             "b[j] = q[ld + j] - fl[5 * ld + j] * q[3 * ld + j] - fl[7 * ld + j];",
             "the lag equation's flap-rate coupling (B21) fed the lag rate", T_ROTOR + T_RBODY),
    Mutation("pp-tail-rotor-drive", "csrc/powerplant.c",
             "const double P_drive = out->P_shaft - (p->tail_rotor_drive ? P_TR : 0.0);",
             "const double P_drive = out->P_shaft;",
             "free rotor does not drive the tail rotor", T_RBODY),
    Mutation("par-blade-share", "csrc/params.c",
             "IB[3 * i + j] = I[3 * i + j] - J[3 * i + j];",
             "IB[3 * i + j] = I[3 * i + j];",
             "blades' inertia counted twice (body inertia not split)", T_RBODY),
    Mutation("mr-twist-sign", "csrc/main_rotor.c",
             "const double twist = m->p.theta_wash * r / m->d.R_bl;",
             "const double twist = -m->p.theta_wash * r / m->d.R_bl;",
             "blade twist sign flipped (Eq. 24)", T_ROTOR),
    Mutation("mr-azimuth-2blades", "csrc/main_rotor.c",
             "2.0 * PI * (double)k / (double)m->p.N_b",
             "PI * (double)k + 0.0 * (double)m->p.N_b",
             "blade azimuths hard-coded for two blades", T_ROTOR),
    Mutation("mr-uniform-mu-swap", "csrc/main_rotor.c",
             "solve_uniform_inflow(m, w, w->mu, w->mu_z,",
             "solve_uniform_inflow(m, w, w->mu_z, w->mu,",
             "mu and mu_z swapped in the uniform-inflow solve", T_ROTOR),
    # -------------------------------------------------------------------- inflow
    Mutation("inf-ge-sign", "csrc/inflow.c",
             "return 1.0 - q / (1.0 + r * r);",
             "return 1.0 + q / (1.0 + r * r);",
             "ground effect raises the induced velocity instead of lowering it (Cheeseman-Bennett)",
             T_INFLOW),
    Mutation("inf-vrs-sign", "csrc/inflow.c",
             "    return vb + delta;",
             "    return vb - delta;",
             "Johnson's vortex-ring-state correction applied with the wrong sign", T_INFLOW),
    Mutation("inf-L-coupling-sign", "csrc/inflow.h",
             "const double yc = (-a * l0 + 0.5 * lc) / D;",
             "const double yc = (a * l0 + 0.5 * lc) / D;",
             "Pitt-Peters L matrix: sign of the lambda_0-lambda_c skew coupling (Eq. 63)", T_INFLOW),
    Mutation("inf-skew-angle", "csrc/inflow.h",
             "return m / (l + hs_inflow_floor_e(V));",
             "return m / hs_inflow_floor_e(V);",
             "wake skew X = sin(chi) instead of tan(chi/2)", T_INFLOW),
    Mutation("inf-ls-lc-swap", "csrc/inflow.h",
             "void hs_inflow_pp_e(int exact, double l0, double ls, double lc, double mu,",
             "void hs_inflow_pp_e(int exact, double l0, double lc, double ls, double mu,",
             "lambda_s and lambda_c swapped in the Pitt-Peters harmonic rows", T_INFLOW),
    Mutation("inf-M11-time-constant", "csrc/inflow.h",
             "d[0] = f0 / HS_INFLOW_M11;",
             "d[0] = f0 / HS_INFLOW_M22;",
             "Pitt-Peters apparent mass of the uniform mode given the harmonic one (time constant)",
             T_INFLOW),
    Mutation("inf-vm-mass-flow", "csrc/inflow.h",
             "const double vm = (mu * mu + lambda * (lambda + lambda_0)) / vt;",
             "const double vm = (mu * mu + lambda * (lambda - lambda_0)) / vt;",
             "mass-flow parameter V_M with the induced part's sign flipped (V_M = V_T in hover)",
             T_INFLOW),
    # ---------------------------------------------------------------- tail rotor
    Mutation("tr-start-climb-sign", "csrc/tail_rotor.c",
             "const double lv = lam[l], u = lv - mu_z[l], V = sqrt(mu2[l] + u * u);",
             "const double lv = lam[l], u = lv + mu_z[l], V = sqrt(mu2[l] + u * u);",
             "the inflow solve's momentum-theory start with the climb velocity's sign flipped "
             "(the same root, in more iterations)", T_TR),
    Mutation("tr-starts-first-lane", "csrc/tail_rotor.c",
             "        if (any == 0.0) break;",
             "        if (act[0] == 0.0) break;",
             "the tail rotors' starts, many together, stop their Newton steps when the first "
             "lane's has converged (the others' starts then depend on their neighbours)", T_TR),
    Mutation("bk-lag-rate", "csrc/blade_kinematics_lanes.inc",
             "Pd0[i] = Om * dpsi0[i] + zd * dz0[i];",
             "Pd0[i] = Om * dpsi0[i] + bd * dz0[i];",
             "the inboard point's velocity takes the flap rate for the lag rate", T_ROTOR),
    Mutation("be-loads-harmonics", "csrc/blade_element_lanes.inc",
             "BR(HS_BL_AERO + 8) = Tx * BR(30);   /* sin psi */",
             "BR(HS_BL_AERO + 8) = Tx * BR(31);   /* sin psi */",
             "the inflow's sine harmonic forced by the blades' cosine thrust moment",
             T_INFLOW + T_ROTOR),
    Mutation("tr-thrust-sign", "csrc/tail_rotor.c",
             "o->F_b[1] = tax1 * Th;",
             "o->F_b[1] = -tax1 * Th;",
             "tail rotor side force against the thrust axis (Eq. 78)", T_TR),
    Mutation("tr-bailey-t2", "csrc/tail_rotor.c",
             "const double t2 = B * B * B / 3.0 + 0.5 * B * mu2;",
             "const double t2 = B * B * B / 3.0;",
             "Bailey coefficient t2 without its advance-ratio term (Eq. 75b)", T_TR),
    Mutation("tr-bracket-negative", "csrc/tail_rotor.c",
             "const int rev = cN < 0.0;",
             "const int rev = 0;",
             "inflow root bracket not reordered for negative thrust", T_TR),
    Mutation("tr-lambda-sign", "csrc/tail_rotor.c",
             "const double lamTR = lam - T->mu_z[l];",
             "const double lamTR = lam + T->mu_z[l];",
             "total tail rotor inflow with the axial speed's sign flipped (Eq. 77)", T_TR),
    Mutation("tr-torque-reaction-sign", "csrc/tail_rotor.c",
             "o->M_b[1] = r2 * o->F_b[0] - r0 * o->F_b[2] + Q * cc;",
             "o->M_b[1] = r2 * o->F_b[0] - r0 * o->F_b[2] - Q * cc;",
             "tail rotor torque reaction on the body with the wrong sign (Eq. 80)", T_TR),
    Mutation("tr-profile-torque", "csrc/tail_rotor.c",
             "const double CQ0 = sigma * CD / 8.0 * (1.0 + 4.6 * T->mu2[l]);",
             "const double CQ0 = sigma * CD / 8.0;",
             "tail rotor profile torque without its advance-ratio growth (Eq. 80)", T_TR),
    # ------------------------------------------------ generated flap-lag terms
    Mutation("fl-coriolis-flap-half", "csrc/flaplag_gen.inc",
             "k->a_b1[0] = 2*Gamma*r*t26 - 2*Omega*t26 - 2*q*t28;",
             "k->a_b1[0] = 2*Gamma*r*t26 - Omega*t26 - 2*q*t28;",
             "Coriolis term 2 Omega beta_dot of the blade acceleration halved (generated)", T_FLAPLAG),
    Mutation("fl-coriolis-lag-dropped", "csrc/flaplag_gen.inc",
             "const double t51 = -Omega*t30 + q*t32 + r*t31;",
             "const double t51 = q*t32 + r*t31;",
             "rotor-speed part of the Coriolis term 2 Omega zeta_dot dropped (generated)", T_FLAPLAG),
    Mutation("fl-centrifugal-dropped", "csrc/flaplag_gen.inc",
             "k->a_c1[0] = -Gamma*(t16*t38 + t18*t43) + t16*t34 + t16*t39 + t16*t41 + t23*t48;",
             "k->a_c1[0] = -Gamma*(t16*t38 + t18*t43) + t16*t39 + t16*t41 + t23*t48;",
             "centrifugal Omega^2 r term of the blade acceleration dropped in x (generated)", T_FLAPLAG),
    # --------------------------------------------------------------------- batch
    Mutation("batch-frozen-stepped", "csrc/batch.c",
             "if (b->status[i] != HS_OK) continue;   /* frozen until reset */",
             "if (b->status[i] == HS_ENOMEM) continue;   /* frozen until reset */",
             "a failed vehicle is stepped on instead of frozen until reset", T_BATCH),
    Mutation("batch-status-unset", "csrc/batch.c",
             "b->status[i] = st;",
             "b->status[i] = HS_OK;",
             "a failed step does not set the vehicle's status", T_BATCH),
    Mutation("batch-partition-skip", "csrc/batch.c",
             "const int lo = (int)((long long)k * b->job.count / b->threads);",
             "const int lo = (int)((long long)k * b->job.count / b->threads) + (k > 0);",
             "thread partition off by one: the first vehicle of each worker's block skipped", T_BATCH),
    Mutation("batch-wind-index", "csrc/batch.c",
             "if (j->wind_E) in->wind_E[c] = j->wind_E[(size_t)i * 3 + c];",
             "if (j->wind_E) in->wind_E[c] = j->wind_E[c];",
             "every vehicle gets vehicle 0's wind", T_BATCH),
    Mutation("batch-engine-index", "csrc/batch.c",
             "    }\n    in->engine_failed = j->engine_failed ? (j->engine_failed[i] != 0) : 0;",
             "    }\n    in->engine_failed = j->engine_failed ? (j->engine_failed[0] != 0) : 0;",
             "every vehicle gets vehicle 0's engine-failure flag", T_BATCH),
    # ------------------------------------------------- vector kernel (batch default)
    Mutation("vec-lane-blade", "csrc/blade_element_lanes.inc",
             "HS_BL_KIN + 6, HS_BL_KIN + 8,   /* Uz = T_bl^T z_HB */",
             "HS_BL_KIN + 6, HS_BL_KIN + 7,   /* Uz = T_bl^T z_HB */",
             "the batch's blade elements (station by station across the blades) take the "
             "induced velocity's direction in the blade frame from the wrong entry of T_bl",
             T_BATCH),
    Mutation("vec-fl-lane-two-blades", "csrc/model.c",
             "hs_main_rotor_lanes(m, kernel, na, xs, ws, na * nb);",
             "hs_main_rotor_lanes(m, kernel, na, xs, ws, na * 2);",
             "the block's blade lanes (sines, cosines, kinematics) made for two blades a vehicle: "
             "a third blade's are left from an earlier call",
             T_BATCH),
    Mutation("vec-stage-coefficient", "csrc/integrate.c",
             "static const double c_stage[3] = {0.5, 0.5, 1.0};",
             "static const double c_stage[3] = {0.5, 1.0, 1.0};",
             "the block RK4's third stage state taken a whole step ahead", T_BATCH),
    Mutation("vec-atan2-quadrant", "csrc/lane_math.h",
             "r = copysign(1.0, x) < 0.0 ? r_left : r;",
             "r = x < -1.0 ? r_left : r;",
             "the kernel's atan2 misses the left half-plane for |x| < 1", T_BATCH + T_ROTOR),
    Mutation("vec-log-exponent", "csrc/lane_math.h",
             "int32_t e = ((hi >> 20) & 0x7FF) - 1023;",
             "int32_t e = ((hi >> 20) & 0x7FF) - 1022;",
             "the kernel's log off by ln 2 (exponent bias)", T_BATCH + T_ROTOR),
    Mutation("vec-re-row", "csrc/blade_element_lanes.inc",
             "for (int l = 0; l < n; ++l) jr[l] = jr[l] + (rk < res[l] ? 1.0 : 0.0);",
             "for (int l = 0; l < n; ++l) jr[l] = jr[l] + (rk < 0.0 * res[l] ? 1.0 : 0.0);",
             "the kernel's Reynolds-number row search stops at the second row", T_BATCH + T_ROTOR),
    Mutation("vec-re-row-first", "csrc/blade_element_lanes.inc",
             "jr[l] = r1 < re ? 1.0 : 0.0;",
             "jr[l] = r1 < 0.0 * re ? 1.0 : 0.0;",
             "the kernel's Reynolds-number row count misses the first row", T_BATCH + T_ROTOR),
    Mutation("vec-newton-result", "csrc/inflow_lanes.inc",
             "            if (!left) {\n                xa = xb;\n                break;",
             "            if (!left) {\n                break;",
             "the lanes' V_T,eff, when its lanes finish on a trip's first pass, returns the "
             "iterates before that pass",
             T_BATCH),
    Mutation("vec-atan2-reduction", "csrc/lane_math.h",
             "const double r_big = PIO4_HI + (r + PIO4_LO);",
             "const double r_big = PIO4_HI - (r + PIO4_LO);",
             "the kernel's atan2 reflects instead of shifting beyond tan(pi/8)", T_BATCH + T_ROTOR),
    Mutation("vec-cells-re-row", "csrc/model.c",
             "cell[2] = c[(j + jn) * na + i];",
             "cell[2] = c[j * na + i];",
             "the blade-element table's cells miss the upper Reynolds row at alpha_i",
             T_BATCH + T_ROTOR),
    Mutation("vec-model-rows-kept", "csrc/model.c",
             "if (!bw.model_rows_ok || memcmp(key, bw.model_key, sizeof key) != 0) {",
             "if (!bw.model_rows_ok) {",
             "a block work area keeps the first model's blade-lane model rows for any model",
             T_BATCH),
    Mutation("vec-stage-state", "csrc/state_lanes.inc",
             "for (int i = 0; i < n; ++i) y[i] = x[i] + h * k[i];",
             "for (int i = 0; i < n; ++i) y[i] = x[i] + 0.5 * h * k[i];",
             "the RK4 stage states take half the stage's step", T_BATCH),
    Mutation("vec-cells-transpose", "csrc/blade_element_lanes.inc",
             "_mm512_store_pd(c1 + l, _mm512_permutex2var_pd(u1, lo, u3));",
             "_mm512_store_pd(c1 + l, _mm512_permutex2var_pd(u0, hi, u2));",
             "the AVX-512 kernel's cell transpose gives c[j+1][i] for c[j][i+1]", T_BATCH,
             cpu="avx512f"),
    Mutation("vec-be-drag-table", "csrc/main_rotor.c",
             "m->be_off[l] = j == 0 ? 0 : off_cd;",
             "m->be_off[l] = j == 0 ? 0 : 0 * off_cd;",
             "the drag stations read the lift table", T_BATCH + T_ROTOR),
    Mutation("vec-be-station-weight", "csrc/main_rotor.c",
             "if (l < HS_BE_STATIONS) m->be_w[l] = q[j]->w[i];",
             "if (l < HS_BE_STATIONS) m->be_w[l] = q[0]->w[i];",
             "the drag stations weighted as the lift ones (tip-loss span)", T_ROTOR),
    Mutation("lu-block-pivot", "csrc/dense_solve.c",
             "        if (fabs(r1[r]) > fabs(r0[r])) {",
             "        if (fabs(r1[r]) > 1e300 * fabs(r0[r])) {",
             "the blade blocks of the coupled solve never pivot", T_BATCH + T_ROTOR),
    Mutation("lu-schur-second-column", "csrc/dense_solve.c",
             "for (int j = 0; j < n0; ++j) ri[j] = ri[j] - c0 * W0[j] - c1 * W1[j];",
             "for (int j = 0; j < n0; ++j) ri[j] = ri[j] - c0 * W0[j];",
             "the Schur complement drops each blade's second (lag) column", T_ROTOR),
    Mutation("vec-lu-pivot", "csrc/dense_solve_lanes.inc",
             "const int gt = a > amax[l];",
             "const int gt = a > amax[l] && k > n;",
             "the lanes' solve never pivots", T_BATCH),
    Mutation("vec-lu-skip", "csrc/dense_solve_lanes.inc",
             "ri[(size_t)j * NL + l] = lf[l] == 0.0 ? v : e;   /* the scalar skip */",
             "ri[(size_t)j * NL + l] = lf[l] < 1e-3 ? v : e;   /* the scalar skip */",
             "the lanes' solve drops small multipliers, not only exact zeros", T_BATCH),
    Mutation("vec-average-body-free", "csrc/trim.c",
             "for (int i = HS_X_N; i <= HS_R; ++i) ks[b][i] = 0.0;   /* the body held */",
             "for (int i = HS_X_N; i <= HS_W; ++i) ks[b][i] = 0.0;   /* the body held */",
             "the vector path's periodic average lets the body velocities move", T_BATCH),
    Mutation("inflow-newton-exit", "csrc/inflow.c",
             "if (fabs(d2f) * step * step <= 2.2e-16 * df * xn)",
             "if (fabs(d2f) * step * step <= 2.2e-4 * df * xn)",
             "the momentum-theory root accepted with a 1e-4 error left", ("tests/test_inflow.py",) + T_BATCH),
    Mutation("vec-inflow-regime", "csrc/inflow_lanes.inc",
             "const int64_t normal = (vz >= 0.0) | (vx >= VXM) | (vz >= VZD);",
             "const int64_t normal = (vz >= 0.0) | (vx >= VXM) | (vz >= VZD - 0.8);",
             "the lanes' inflow takes part of the vortex-ring state as momentum theory", T_BATCH),
    Mutation("vec-tr-axial-sign", "csrc/model.c",
             "mu_z[nq] = -T->mu_z[v];",
             "mu_z[nq] = T->mu_z[v];",
             "the block's tail rotors see their axial flow reversed", T_BATCH),
    Mutation("vec-sincos-quadrant", "csrc/lane_math.h",
             "*c = ((q + 1) & 2) ? -cv : cv;",
             "*c = (q & 2) ? -cv : cv;",
             "the lanes' cosine with the sine's quadrant signs", T_BATCH),
    Mutation("vec-trig-flap-lag", "csrc/main_rotor.c",
             "hs_sincos_lanes(kernel, nl, rows + 12 * ld, rows + 34 * ld, rows + 35 * ld);",
             "hs_sincos_lanes(kernel, nl, rows + 13 * ld, rows + 34 * ld, rows + 35 * ld);",
             "the blade kinematics get the lag angle's sine for the flap angle's", T_BATCH + T_ROTOR),
    Mutation("vec-frozen-in-block", "csrc/batch.c",
             "            if (b->status[i] != HS_OK) continue;\n            if (j->active",
             "            if (b->status[i] == HS_ENOMEM) continue;\n            if (j->active",
             "the vector path steps a failed vehicle on instead of freezing it", T_BATCH),
    # ---------------------------------------------------------------------- envs
    Mutation("env-sink-cmp", "helisim/envs/_sim.py",
             'put(first & (self.td["sink_rate"] > self.sink_crash), "crash_sink")',
             'put(first & (self.td["sink_rate"] < self.sink_crash), "crash_sink")',
             "crash sink-rate threshold comparison flipped", T_ENVS),
    Mutation("env-action-offset", "helisim/envs/_sim.py",
             "return self.lo + (a + 1.0) * 0.5 * (self.hi - self.lo)",
             "return self.lo + a * 0.5 * (self.hi - self.lo)",
             "action mapping onto the actuator range loses its (a + 1) offset", T_ENVS),
    Mutation("env-obs-height", "helisim/envs/_sim.py",
             "o[:, 12] = (-x[:, S.x_Z] - self.P.skid_z) / 20.0",
             "o[:, 12] = (-x[:, S.x_Z] + self.P.skid_z) / 20.0",
             "skid-height observation with the skid offset's sign flipped", T_ENVS),
    Mutation("env-obs-heading", "helisim/envs/_sim.py",
             "dpsi = x[:, S.psi] - self.psi_ref",
             "dpsi = x[:, S.psi]",
             "heading observation absolute instead of relative to the target heading", T_ENVS),
    Mutation("env-hover-penalty-sign", "helisim/envs/_sim.py",
             "r[terminated] -= 50.0",
             "r[terminated] += 50.0",
             "hover task rewards a failed episode's end instead of penalising it", T_ENVS),
    Mutation("env-reset-time-all", "helisim/envs/_sim.py",
             "self.t[idx] = 0.0",
             "self.t[:] = 0.0",
             "resetting some environments zeroes every environment's episode clock", T_ENVS),
    Mutation("env-touchdown-reward-sign", "helisim/envs/_sim.py",
             'r[first & active] += -2.0 * self.td["sink_rate"][first & active]',
             'r[first & active] += 2.0 * self.td["sink_rate"][first & active]',
             "autorotation touchdown reward pays for sink rate instead of charging it", T_ENVS),
    Mutation("env-autoreset-steps-reset-env", "helisim/envs/vector.py",
             "            active = ~rs\n",
             "            active = self._all\n",
             "NEXT_STEP autoreset step also steps (and rewards) the sub-environment it resets",
             T_ENVS),
    # ----------------------------------------------------------------- Python layer
    Mutation("py-trim-vz-sign", "helisim/trim.py",
             "res = heli._model.trim([V_N, V_E, -V_Z],",
             "res = heli._model.trim([V_N, V_E, V_Z],",
             "trim API's V_Z-up convention lost", T_PY),
)

#: Mutations judged equivalent (no observable behaviour change), with the reason.
EQUIVALENT: dict[str, str] = {}


def tracked_files(root: Path) -> list[str]:
    out = subprocess.run(["git", "ls-files", "-z"], cwd=root, check=True,
                         capture_output=True).stdout.decode()
    return [f for f in out.split("\0") if f]


def check(mutations, root: Path = ROOT) -> list[str]:
    """Problems with the list: a find text absent or ambiguous, a test file missing."""
    problems = []
    ids = [m.id for m in mutations]
    for dup in sorted({i for i in ids if ids.count(i) > 1}):
        problems.append(f"duplicate id {dup}")
    for m in mutations:
        path = root / m.file
        if not path.is_file():
            problems.append(f"{m.id}: file {m.file} does not exist")
            continue
        n = path.read_text().count(m.find)
        if n != 1:
            problems.append(f"{m.id}: find text occurs {n} times in {m.file} (must be once)")
        if m.find == m.replace:
            problems.append(f"{m.id}: replace equals find")
        for t in m.tests:
            if t.startswith("--deselect="):      # a test left out: "--deselect=FILE::NAME"
                f, _, name = t[len("--deselect="):].partition("::")
                if not (root / f).is_file() or f"def {name}(" not in (root / f).read_text():
                    problems.append(f"{m.id}: deselected test {t} does not exist")
            elif not (root / t).is_file():
                problems.append(f"{m.id}: test file {t} does not exist")
        if not m.tests:
            problems.append(f"{m.id}: no tests selected")
        if m.cpu and m.cpu not in KERNEL_CPU_FLAGS:
            problems.append(f"{m.id}: cpu={m.cpu!r} is not a flag a kernel needs "
                            f"({', '.join(sorted(KERNEL_CPU_FLAGS))}): it would never run")
    return problems


def copy_tree(dst: Path) -> None:
    for f in tracked_files(ROOT):
        src = ROOT / f
        if not src.is_file():
            continue
        out = dst / f
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, out)
    shared = ROOT.parent / "shared"
    if shared.is_dir():               # tests read ../shared/reference beside the tree
        (dst.parent / "shared").symlink_to(shared.resolve())


def build(tree: Path, target: Path, log: Path) -> bool:
    env = dict(os.environ)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    r = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-build-isolation",
                        "--no-deps", "--target", str(target), str(tree)],
                       capture_output=True, text=True, env=env)
    log.write_text(r.stdout + r.stderr)
    return r.returncode == 0


FAILED_RE = re.compile(r"^(?:FAILED|ERROR) (\S+)", re.M)


def run_tests(tree: Path, target: Path, tests, timeout: float) -> tuple[str, list[str], float]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(target) + os.pathsep + env.get("PYTHONPATH", "")
    env["PATH"] = str(target / "bin") + os.pathsep + str(Path(sys.executable).parent) + os.pathsep \
        + env.get("PATH", "")
    t0 = time.perf_counter()
    try:
        r = subprocess.run([sys.executable, "-P", "-m", "pytest", "-q", "-p", "no:cacheprovider",
                            "--maxfail=5", "-rfE", "-o", "addopts=", *tests],
                           cwd=tree, capture_output=True, text=True, env=env, timeout=timeout)
    except subprocess.TimeoutExpired:
        return "killed (timeout)", ["(timeout)"], time.perf_counter() - t0
    dt = time.perf_counter() - t0
    if r.returncode == 0:
        return "survived", [], dt
    if r.returncode == 5:
        # no test ran (all skipped, e.g. an optional dependency missing): not a kill
        return "untested", [r.stdout.strip().splitlines()[-1] if r.stdout.strip() else ""], dt
    killers = FAILED_RE.findall(r.stdout)
    if not killers:
        killers = [f"(pytest exit {r.returncode}) " + r.stdout.strip().splitlines()[-1]
                   if r.stdout.strip() else f"(pytest exit {r.returncode})"]
    return "killed", killers, dt


def run_one(m: Mutation | None, tests, timeout: float, keep: bool) -> dict:
    with tempfile.TemporaryDirectory(prefix="hs-mutant-") as tmp:
        tree = Path(tmp) / "tree"
        target = Path(tmp) / "site"
        copy_tree(tree)
        if m is not None:
            p = tree / m.file
            p.write_text(p.read_text().replace(m.find, m.replace, 1))
        t0 = time.perf_counter()
        ok = build(tree, target, Path(tmp) / "build.log")
        t_build = time.perf_counter() - t0
        if not ok:
            log = (Path(tmp) / "build.log").read_text()
            return {"status": "stillborn", "killers": [log.strip().splitlines()[-1] if log else ""],
                    "t_build": t_build, "t_test": 0.0}
        status, killers, t_test = run_tests(tree, target, tests, timeout)
        if keep:
            shutil.copytree(tmp, ROOT / "build" / f"mutant-{m.id if m else 'baseline'}",
                            dirs_exist_ok=True, symlinks=True)
        return {"status": status, "killers": killers, "t_build": t_build, "t_test": t_test}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", nargs="+", metavar="ID", help="run only these mutations")
    ap.add_argument("--check", action="store_true", help="check that every mutation applies; run nothing")
    ap.add_argument("--list", action="store_true", help="list the mutations")
    ap.add_argument("--json", type=Path, help="write the results as JSON here")
    ap.add_argument("--timeout", type=float, default=600.0, help="test timeout per mutation [s]")
    ap.add_argument("--no-baseline", action="store_true",
                    help="skip the unmutated run that checks the selections pass")
    ap.add_argument("--keep", action="store_true", help="keep mutated trees under build/")
    args = ap.parse_args(argv)

    problems = check(MUTATIONS)
    if args.check or problems:
        for p in problems:
            print(f"mutate.py: {p}", file=sys.stderr)
        if not problems:
            print(f"{len(MUTATIONS)} mutations apply cleanly ({len(EQUIVALENT)} documented equivalent)")
        return 1 if problems else 0
    if args.list:
        for m in MUTATIONS:
            print(f"{m.id:30s} {m.file:24s} {m.what}")
        return 0
    todo = list(MUTATIONS)
    if args.only:
        unknown = set(args.only) - {m.id for m in MUTATIONS}
        if unknown:
            print(f"mutate.py: unknown mutation id(s): {', '.join(sorted(unknown))}", file=sys.stderr)
            return 2
        todo = [m for m in MUTATIONS if m.id in args.only]
    todo = [m for m in todo if m.id not in EQUIVALENT]

    results = {}
    if not args.no_baseline:
        sel = sorted({t for m in todo for t in m.tests})
        print(f"baseline: unmutated tree against {len(sel)} test files ...", flush=True)
        base = run_one(None, sel, args.timeout, False)
        if base["status"] != "survived":
            print(f"mutate.py: the unmutated tree fails its own selection: {base}", file=sys.stderr)
            return 1
        print(f"baseline passes ({base['t_build']:.0f} s build, {base['t_test']:.0f} s tests)")
    t_all = time.perf_counter()
    flags = cpu_flags()
    for i, m in enumerate(todo, 1):
        print(f"[{i}/{len(todo)}] {m.id} ...", end=" ", flush=True)
        if m.cpu and m.cpu not in flags:
            r = {"status": "untested", "t_build": 0.0, "t_test": 0.0,
                 "killers": [f"needs a CPU with {m.cpu}: the mutated code does not run on this one"]}
        else:
            r = run_one(m, m.tests, args.timeout, args.keep)
        results[m.id] = {"file": m.file, "what": m.what, **r}
        print(f"{r['status']} ({r['t_build'] + r['t_test']:.0f} s)", flush=True)

    print()
    print(f"{'mutation':30s} {'status':10s} {'file':22s} killed by / what")
    print("-" * 106)
    for mid, r in results.items():
        killers = ", ".join(k.split("::")[-1] for k in r["killers"][:3]) or r["what"]
        print(f"{mid:30s} {r['status']:10s} {r['file']:22s} {killers}")
    for mid, why in EQUIVALENT.items():
        print(f"{mid:30s} {'equivalent':10s} {'':22s} {why}")
    n_surv = sum(r["status"] == "survived" for r in results.values())
    n_kill = sum(r["status"].startswith("killed") for r in results.values())
    n_still = sum(r["status"] == "stillborn" for r in results.values())
    n_untested = sum(r["status"] == "untested" for r in results.values())
    print(f"\n{n_kill} killed, {n_surv} survived, {n_still} stillborn, {n_untested} untested, "
          f"{len(EQUIVALENT)} equivalent; {time.perf_counter() - t_all:.0f} s")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"results": results, "equivalent": EQUIVALENT}, indent=2))
    return 1 if n_surv or n_still or n_untested else 0


if __name__ == "__main__":
    sys.exit(main())

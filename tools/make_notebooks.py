"""Write the example notebooks under notebooks/ from the cell sources below.

Usage: python tools/make_notebooks.py   (the notebooks are stored unexecuted;
the test suite executes them with nbmake).
"""
from __future__ import annotations

from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent

RIGID_BODY = [
    ("markdown", """# The T-REX rigid body (paper Section 2, Eqs. 1-5)

This notebook exercises the twelve-state rigid-body equations of `helisim` on
the built-in Align T-REX (paper Table 1) alone: the rotor components are
switched off and the body is driven by the external force/moment hook. First
a torque-free tumble, which must conserve kinetic energy and the inertial
angular momentum, then a hover with the weight held by an ideal lift force
and a roll-moment doublet."""),
    ("code", """import numpy as np
import matplotlib.pyplot as plt
import helisim as hs
from helisim import StateIndex as S

RIGID = hs.Helicopter.RIGID_BODY_ONLY   # rotor, tail rotor, fuselage, tails off
heli = hs.Helicopter(hs.Params.trex(g=0.0), components=RIGID)   # free body: gravity off
print(heli)
print("default step:", heli.dt_default, "s = 1/24 rotor revolution")"""),
    ("markdown", """## Torque-free tumble

With no external moment, the rotational kinetic energy `0.5 w.I.w` and the
angular momentum `T_ob I w` (in the earth frame) are constants of motion. RK4
at the paper's step keeps them to about 1e-7 over 10 s."""),
    ("code", """x = heli.initial_state(p=2.0, q=-1.5, r=2.5)
hist = hs.simulate(heli, x, 10.0, record_every=12)
I = heli.derived["inertia"]
w = hist.x[:, [S.p, S.q, S.r]]
E = 0.5 * np.einsum("ni,ij,nj->n", w, I, w)
H = np.array([hs._core.T_ob(*hist.x[k, [S.phi, S.theta, S.psi]]) @ I @ w[k] for k in range(len(w))])
fig, ax = plt.subplots(1, 2, figsize=(10, 3.5))
ax[0].plot(hist.t, w); ax[0].set_xlabel("t [s]"); ax[0].set_ylabel("body rates [rad/s]")
ax[0].legend(["p", "q", "r"])
ax[1].semilogy(hist.t[1:], np.abs(E[1:] / E[0] - 1), label="energy")
ax[1].semilogy(hist.t[1:], np.linalg.norm(H[1:] - H[0], axis=1) / np.linalg.norm(H[0]), label="|H - H0|/|H0|")
ax[1].set_xlabel("t [s]"); ax[1].set_ylabel("relative drift"); ax[1].legend()
fig.tight_layout()
drift = abs(E[-1] / E[0] - 1)
print(f"energy drift after 10 s: {drift:.2e}")
assert drift < 1e-6"""),
    ("markdown", """## Hover with a roll-moment doublet

An ideal lift force equal to the weight along body -z holds the vehicle; a
0.05 N m roll doublet tilts it, and the tilted lift then accelerates it
sideways."""),
    ("code", """heli = hs.Helicopter(components=RIGID)
p = heli.params
def doublet(t, x):
    return np.array([0.05 if 0.2 <= t < 0.45 else -0.05 if 0.45 <= t < 0.7 else 0.0, 0, 0])
hist = hs.simulate(heli, heli.initial_state(altitude=30.0), 3.0,
                   force=[0, 0, -p.mass * p.g], moment=doublet)
hist.plot(title="T-REX rigid body: roll-moment doublet")"""),
]


MAIN_ROTOR = [
    ("markdown", """# The T-REX main rotor on a test stand (paper Section 3)

The body is held at hover (`components={"rigid_body": False}`), so only the
two blades move: each flaps and lags about its own hinges (Pitch-Lag-Flap,
Eqs. 25-61, derived symbolically) under blade-element loads from the NACA 0015
table, with quasi-steady uniform inflow. We look at

1. the collective sweep: thrust and power against collective, next to
   blade-element momentum theory;
2. the blade's response to a cyclic step: the flapping settles into a tilted
   tip-path plane within a few revolutions, and the stiff flap spring
   (K_Sbeta = 162.69 N m/rad) turns the tilt into a hub moment."""),
    ("code", """import numpy as np
import matplotlib.pyplot as plt
import helisim as hs
from helisim import StateIndex as S

stand = hs.Helicopter(components={"rigid_body": False})
p, d = stand.params, stand.derived
DEG = np.pi / 180
x0 = stand.initial_state(altitude=30.0)

def settled(theta0_deg, revs=8):
    u = np.array([theta0_deg * DEG, 0, 0, 0])
    x = stand.step(x0, u, n=24 * revs)
    L = [stand.loads(stand.step(x, u, n=k), u) for k in range(24)]
    return np.mean([l["thrust"] for l in L]), np.mean([l["power"] for l in L]), L[0]["lambda"][0]

coll = np.arange(0.0, 10.1, 1.0)
res = np.array([settled(c) for c in coll])
fig, ax = plt.subplots(1, 2, figsize=(10, 3.5))
ax[0].plot(coll, res[:, 0], "o-", label="helisim (rev mean)")
ax[0].axhline(p.mass * p.g, ls="--", color="k", lw=0.8, label="weight")
ax[0].set_xlabel("collective [deg]"); ax[0].set_ylabel("thrust [N]"); ax[0].legend()
ax[1].plot(coll, res[:, 1], "o-", color="C3")
ax[1].set_xlabel("collective [deg]"); ax[1].set_ylabel("main-rotor power [W]")
fig.tight_layout()
assert np.all(np.diff(res[:, 0]) > 0), "thrust must rise with collective"
print("hover collective for the weight: %.2f deg" % np.interp(p.mass * p.g, res[:, 0], coll))"""),
    ("markdown", """## Cyclic step

A 2-degree step of longitudinal cyclic at t = 0.2 s. The paper's pitch law
(Eq. 23) is theta_0 + theta_1c cos(psi + psi_PA) + theta_1s sin(psi + psi_PA), with
the azimuth zero over the tail and increasing with rotation (clockwise seen
from above for the T-REX, Gamma = -1)."""),
    ("code", """u0 = np.array([5 * DEG, 0, 0, 0])
step = lambda t, x: u0 + (np.array([0, 0, 2 * DEG, 0]) if t >= 0.2 else 0)
hist = hs.simulate(stand, x0, 0.6, u=step, record_loads=True)
fig, ax = plt.subplots(1, 2, figsize=(11, 3.5))
ax[0].plot(hist.t, hist["beta_0"] / DEG, label="blade 0")
ax[0].plot(hist.t, hist["beta_1"] / DEG, label="blade 1")
ax[0].set_xlabel("t [s]"); ax[0].set_ylabel("flap [deg]"); ax[0].legend()
ax[1].plot(hist.t, hist.loads["beta_1c"] / DEG, label="beta_1c")
ax[1].plot(hist.t, hist.loads["beta_1s"] / DEG, label="beta_1s")
ax[1].plot(hist.t, hist.loads["M_MR"][:, 1], label="pitch moment M_y [N m]")
ax[1].set_xlabel("t [s]"); ax[1].legend()
fig.tight_layout()"""),
]


def build(cells) -> nbformat.NotebookNode:
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    for kind, src in cells:
        nb.cells.append(nbformat.v4.new_markdown_cell(src) if kind == "markdown"
                        else nbformat.v4.new_code_cell(src))
    return nb


TRIM = [
    ("markdown", """# Trim sweeps and local linear models (paper Section 7.1, Figs. 6-11)

`helisim.trim` finds the four controls and the roll and pitch angles (and, in
autorotation, the rotor speed) that make the revolution-averaged accelerations
vanish, with the blade and inflow states time-marched onto their periodic
orbit, as in the paper. `trim_sweep` continues from point to point. V_Z is
positive UP here, as in the paper."""),
    ("code", """import numpy as np
import matplotlib.pyplot as plt
import helisim as hs

heli = hs.Helicopter()
DEG = np.pi / 180
sweeps = {
    "V_N": hs.trim_sweep(heli, "V_N", np.arange(0.0, 21.0, 2.0), progress=False),
    "V_E": hs.trim_sweep(heli, "V_E", np.arange(-8.0, 9.0, 2.0), progress=False),
    "V_Z": hs.trim_sweep(heli, "V_Z", np.arange(4.0, -6.5, -1.0), progress=False),
}
fig, ax = plt.subplots(3, 3, figsize=(13, 9))
for col, (axis, sw) in enumerate(sweeps.items()):
    v = sw.values
    ax[0, col].plot(v, sw["theta_0"] / DEG, "o-", label="theta_0")
    ax[0, col].plot(v, sw["theta_TR"] / DEG, "s-", label="theta_TR")
    ax[1, col].plot(v, sw["phi"] / DEG, "o-", label="phi")
    ax[1, col].plot(v, sw["theta"] / DEG, "s-", label="theta")
    ax[2, col].plot(v, sw["power"], "o-", color="C3", label="P_MR")
    ax[2, col].set_xlabel(f"{axis} [m/s]")
    for r in range(3):
        ax[r, col].grid(True, alpha=0.3)
        ax[r, col].legend(fontsize=8)
ax[0, 0].set_ylabel("collectives [deg]"); ax[1, 0].set_ylabel("attitude [deg]"); ax[2, 0].set_ylabel("power [W]")
fig.tight_layout()
P = sweeps["V_N"]["power"]
bucket = sweeps["V_N"].values[np.argmin(P)]
print("bucket speed ~ %.0f m/s" % bucket)
# the paper's trends (Section 7.1): a power bucket at 11-13 m/s (sampled every 2 m/s here),
# more power in hover than at the bucket and at 20 m/s than at the bucket, more power
# sideward to starboard than to port for the CW rotor, and more power in climb than in hover
assert 9.0 <= bucket <= 14.0 and P[0] > P.min() and P[-1] > P.min()
PE, VE = sweeps["V_E"]["power"], sweeps["V_E"].values
assert PE[VE == 8.0][0] > PE[VE == -8.0][0]
PZ, VZ = sweeps["V_Z"]["power"], sweeps["V_Z"].values
assert PZ[VZ == 4.0][0] > PZ[VZ == 0.0][0]"""),
    ("markdown", """## Steady autorotation and the local LTI model in hover

The paper's third dynamic test case starts from a steady autorotation at
(V_N, V_Z) = (6, -6) m/s. The revolution-averaged rigid-body model gives the
hover modes; the paper reports times to double of 0.9-2.3 s."""),
    ("code", """auto = heli.trim(V_N=6.0, V_Z=-6.0, engine="off")
print(auto.summary())
hover = heli.trim()
lin = heli.linearize(hover)
print(lin.reduced.mode_table())
t2 = lin.reduced.time_to_double()
print("time to double [s]:", t2)
# the paper: steady autorotation at (6, -6) m/s exists near the nominal rotor speed, and
# the hover's unstable modes double in 0.9-2.3 s
assert auto.converged and abs(auto.Omega / heli.params.Omega_nom - 1) < 0.15
assert len(t2) > 0 and all(0.9 <= t <= 2.3 for t in t2)"""),
]

FLOQUET_INFLOW = [
    ("markdown", """# Floquet analysis and low-thrust cyclic inflow (issue 9)

A rotor with individual blades makes the helicopter a *periodic* system. Its
stability is given by the characteristic multipliers of the monodromy matrix over
one rotor revolution (`helisim.floquet`, `linearize(...).floquet`), not by the
Jacobian at one azimuth. Here the Floquet exponents at hover are compared with the
revolution-averaged rigid-body model, and the cyclic control power of the rotor
is followed down to zero thrust (the Pitt-Peters cyclic inflow gain goes as
1 / V_M; see `docs/inflow_notes.md` for the remedy)."""),
    ("code", """import numpy as np
import matplotlib.pyplot as plt
import helisim as hs

DEG = np.pi / 180
heli = hs.Helicopter()
hover = heli.trim()
lin = heli.linearize(hover)
print("Floquet (full periodic system):")
print(lin.floquet.mode_table())
print("\\nrevolution-averaged rigid-body model:")
print(lin.reduced.mode_table())
t2_f, t2_a = lin.floquet.time_to_double(), lin.reduced.time_to_double()
print(f"\\ntime to double: Floquet {t2_f[0]:.3f} s, averaged {t2_a[0]:.3f} s")
# one unstable mode in both, the same to a few per cent, in the paper's 0.9-2.3 s
assert len(t2_f) == 1 and len(t2_a) == 1
assert abs(t2_f[0] / t2_a[0] - 1) < 0.05 and 0.9 <= t2_f[0] <= 2.3"""),
    ("code", """fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
th = np.linspace(0, 2 * np.pi, 400)
ax[0].plot(np.cos(th), np.sin(th), "k-", lw=0.8)
rho = np.array([m.multiplier for m in lin.floquet.modes])
ax[0].plot(rho.real, rho.imag, "o", label="Floquet multipliers")
ax[0].plot(rho.real, -rho.imag, "o", color="C0")
ax[0].set_aspect("equal"); ax[0].set_xlabel("Re rho"); ax[0].set_ylabel("Im rho")
ax[0].set_title("characteristic multipliers (unit circle: stability limit)")
eta = np.array([m.exponent for m in lin.floquet.modes])
s_avg = np.array([m.eigenvalue for m in lin.reduced.modes])
ax[1].plot(eta.real, eta.imag, "o", label="Floquet exponents")
ax[1].plot(s_avg.real, s_avg.imag, "x", ms=9, label="averaged model")
ax[1].set_xlim(-3, 1.5); ax[1].set_ylim(-0.2, 1.5); ax[1].axvline(0, color="k", lw=0.8)
ax[1].set_xlabel("Re [1/s]"); ax[1].set_ylabel("Im [rad/s]"); ax[1].legend()
ax[1].set_title("body modes at hover")
for a in ax: a.grid(alpha=0.3)
fig.tight_layout()"""),
    ("markdown", """## Rotor modes in vacuum

With the aerodynamics off and the body held, each blade is a linear oscillator:
flap at 1.149/rev (hinge spring), lag at 0.408/rev with the damper's damping ratio
0.68. The Floquet exponents reproduce them."""),
    ("code", """vac = hs.Helicopter(hs.Params.trex(g=0.0), components={"rotor_aero": False, "rigid_body": False})
fl = vac.floquet(vac.initial_state(altitude=100.0), np.zeros(4))
print(fl.mode_table())
nu = sorted({round(m.frequency_per_rev, 3) for m in fl.modes})
assert nu == [0.408, 1.149], nu"""),
    ("markdown", """## Cyclic control power at low thrust

Rotor stand (body held), hover: flapping per degree of lateral cyclic with the
Pitt-Peters inflow, as a fraction of the flapping with uniform inflow (no cyclic
inflow), against thrust. With the bare 1e-3 floor on V_M the cyclic inflow ate
the cyclic at low thrust (7.4 % of the flapping at zero thrust); the harmonic
rows now carry the moment-induced mass flux of annulus momentum theory."""),
    ("code", """def flapping_per_degree(h, theta_0, revs=40):
    out = []
    for c in (0.0, 1.0 * DEG):
        u = np.array([theta_0, c, 0.0, 0.0])
        x = h.step(h.initial_state(altitude=100.0, controls=u), u, n=24 * revs)
        T = b1c = b1s = 0.0
        for _ in range(24):
            L = h.loads(x, u)
            T += L["thrust"] / 24; b1c += L["beta_1c"] / 24; b1s += L["beta_1s"] / 24
            x = h.step(x, u)
        out.append((T, b1c, b1s))
    (T0, c0, s0), (_, c1, s1) = out
    return T0, np.hypot(c1 - c0, s1 - s0) / DEG

stand = hs.Helicopter(components={"rigid_body": False})
uniform = hs.Helicopter(components={"rigid_body": False}, inflow="uniform")
W = heli.params.mass * heli.params.g
th0 = np.array([0.0, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.2, 6.0])
res = np.array([[*flapping_per_degree(stand, t * DEG), flapping_per_degree(uniform, t * DEG)[1]]
                for t in th0])
T_W, f_dyn, f_uni = res[:, 0] / W, res[:, 1], res[:, 2]
fig, ax = plt.subplots(figsize=(7, 4.2))
ax.plot(T_W, f_dyn, "o-", label="Pitt-Peters + Johnson (dynamic inflow)")
ax.plot(T_W, f_uni, "s--", label="uniform inflow (no cyclic inflow)")
ax.plot(T_W, f_dyn / f_uni, "^-", label="ratio")
ax.set_xlabel("thrust / weight"); ax.set_ylabel("flapping per degree of cyclic [deg/deg]")
ax.grid(alpha=0.3); ax.legend(); ax.set_title("cyclic control power against thrust (rotor stand)")
fig.tight_layout()
for t, r in zip(T_W, f_dyn / f_uni):
    print(f"T/W {t:6.3f}: {100 * r:5.1f} % of the uniform-inflow flapping")
# finite control power at zero thrust (was 7.4 %), rising monotonically with thrust
assert (f_dyn / f_uni)[0] > 0.3 and np.all(np.diff(f_dyn / f_uni) > 0)"""),
]

NOTEBOOKS = {"01_rigid_body.ipynb": RIGID_BODY, "02_main_rotor.ipynb": MAIN_ROTOR,
             "03_trim_and_linear_models.ipynb": TRIM}
NOTEBOOKS["04_floquet_and_inflow.ipynb"] = FLOQUET_INFLOW

AUTOROTATION = [
    ("markdown", """# Autorotation: engine failure, rotor-speed decay, steady autorotation, flare

The paper's engine model (Section 3.7, Eqs. 70-73): after a failure the shaft
power decays with the time constant tau_p (Eq. 71) and the rotor speed follows
from the torque balance. We fly the T-REX open loop (no pilot but the collective
input stated) through

1. an engine failure from hover and from V_N = 10 m/s, with the collective held
   and with the collective lowered to the autorotation value 0.3 s after the failure;
2. the steady autorotation at (V_N, V_Z) = (6, -6) m/s (the paper's third case);
3. a collective flare near the ground from that autorotation, with the skids
   on and the run stopped at ground contact."""),
    ("code", """import numpy as np
import matplotlib.pyplot as plt
import helisim as hs
from helisim import scenarios as sc
from helisim import StateIndex as S

DEG = np.pi / 180
heli = hs.Helicopter()
runs = {}
for V in (0.0, 10.0):
    for delay in (None, 0.3):
        runs[(V, delay)] = sc.engine_failure(heli, V_N=V, t_fail=0.5, t_end=2.5, collective_delay=delay)[1]
fig, ax = plt.subplots(1, 2, figsize=(12, 4))
for (V, delay), h in runs.items():
    lab = f"V_N = {V:g} m/s, " + ("collective held" if delay is None else f"collective down after {delay} s")
    ax[0].plot(h.t, h["Omega"], label=lab)
    ax[1].plot(h.t, h.altitude, label=lab)
ax[0].set_ylabel("rotor speed [rad/s]"); ax[1].set_ylabel("altitude [m]")
for a in ax:
    a.axvline(0.5, color="k", lw=0.8, ls="--"); a.set_xlabel("t [s]"); a.grid(alpha=0.3); a.legend(fontsize=7)
fig.tight_layout()
for V in (0.0, 10.0):
    held, lowered = runs[(V, None)]["Omega"][-1], runs[(V, 0.3)]["Omega"][-1]
    print(f"V_N = {V:g} m/s: Omega after 2 s: {held:.1f} rad/s (held), {lowered:.1f} rad/s (lowered)")
    # the rotor decays after the failure, and lowering the collective saves rotor speed
    assert held < 0.85 * heli.params.Omega_nom and lowered > held + 5.0"""),
    ("markdown", """## Steady autorotation and flare

The autorotation trim solves the rotor speed with dOmega/dt = 0 (engine off).
From it, at 12 m, we pull 4 deg of collective below 5 m: the rotor's kinetic
energy buys thrust, the touchdown sink rate drops, and the rotor speed with it.
Open loop, the collective pull also rolls the vehicle (tail-rotor and torque
coupling; no pilot corrects it).  The envelope's crash check is off
(`envelope={"crash": False}`) so that a hard touchdown is recorded (`h.crashed`)
rather than raised as a `CrashError`."""),
    ("code", """hg = hs.Helicopter(components={"ground_contact": True}, envelope={"crash": False})
auto = hg.trim(V_N=6.0, V_Z=-6.0, engine="off", altitude=12.0)
print(auto.summary())
assert auto.converged and 0.8 < auto.Omega / hg.params.Omega_nom < 1.2
touch = {}
fig, ax = plt.subplots(1, 3, figsize=(14, 3.8))
for pull in (0.0, 4.0):
    def u(t, x, pull=pull):
        c = auto.controls.copy()
        if -x[S.x_Z] < 5.0:
            c[0] += pull * DEG
        return c
    h = hs.simulate(hg, auto.state, 4.0, u=u, engine_failure_time=0.0, stop_on="ground_contact")
    touch[pull] = (h.ground["contact_sink_rate"][-1], h["Omega"][-1])
    lab = "no flare" if pull == 0 else f"{pull:g} deg collective below 5 m"
    ax[0].plot(h.t, h.altitude, label=lab); ax[1].plot(h.t, h.sink_rate, label=lab); ax[2].plot(h.t, h["Omega"], label=lab)
    print(f"{lab}: touchdown after {h.t[-1]:.2f} s ({h.stop_reason}), sink rate {touch[pull][0]:.2f} m/s, "
          f"Omega {touch[pull][1]:.1f} rad/s, crash {h.crashed}")
for a, lab in zip(ax, ("altitude [m]", "sink rate [m/s]", "rotor speed [rad/s]")):
    a.set_ylabel(lab); a.set_xlabel("t [s]"); a.grid(alpha=0.3); a.legend(fontsize=8)
fig.tight_layout()
assert touch[4.0][0] < touch[0.0][0] - 1.0 and touch[4.0][1] < touch[0.0][1]"""),
]

LINEAR = [
    ("markdown", """# Linear models: modes and Bode plots (paper Section 7.1)

`Helicopter.linearize` gives the full model (every blade and inflow state) and
the revolution-averaged rigid-body model (u, v, w, p, q, r, phi, theta, psi)
about a trim. Here: the T-REX hover and 10 m/s modes, and the frequency
response of the rigid-body model from the cyclics to the body rates, compared
with the nonlinear model's response to a small cyclic doublet."""),
    ("code", """import numpy as np
import matplotlib.pyplot as plt
import helisim as hs
from helisim import scenarios as sc

heli = hs.Helicopter()
lins = {V: heli.linearize(heli.trim(V_N=V), floquet_model=False).reduced for V in (0.0, 10.0)}
for V, lin in lins.items():
    print(f"V_N = {V:g} m/s")
    print(lin.mode_table())
T2 = lins[0.0].time_to_double()
print("hover time to double [s]:", T2)
assert any(0.5 < t < 3.0 for t in T2)   # the paper: 0.9-2.3 s"""),
    ("code", """lin = lins[0.0]
w = np.logspace(-1, 2, 200)          # rad/s
I = np.eye(lin.A.shape[0])
G = np.array([np.linalg.solve(1j * wk * I - lin.A, lin.B) for wk in w])   # (n_w, n_x, n_u)
ip, iq = lin.states.index("p"), lin.states.index("q")
i1c, i1s = lin.inputs.index("theta_1c"), lin.inputs.index("theta_1s")
fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
for (i, j, lab) in ((ip, i1c, "p / theta_1c"), (iq, i1s, "q / theta_1s")):
    ax[0].semilogx(w, 20 * np.log10(np.abs(G[:, i, j])), label=lab)
    ax[1].semilogx(w, np.degrees(np.unwrap(np.angle(G[:, i, j]))), label=lab)
ax[0].set_ylabel("magnitude [dB]"); ax[1].set_ylabel("phase [deg]"); ax[1].set_xlabel("frequency [rad/s]")
for a in ax:
    a.grid(alpha=0.3, which="both"); a.legend()
fig.suptitle("T-REX hover: rigid-body model, cyclic to body rates")
fig.tight_layout()
# on-axis roll response dominates the off-axis pitch response to lateral cyclic at 10 rad/s
k = np.argmin(np.abs(w - 10.0))
assert abs(G[k, ip, i1c]) > abs(G[k, iq, i1c])"""),
    ("markdown", """## Linear vs nonlinear: a small lateral-cyclic doublet

The linear model's response (deviations from trim, RK4 on x' = A x + B u) is
compared with the nonlinear model's over one second, by the VAF of the roll rate.
The linear model is revolution-averaged, so both are averaged over one rotor
revolution (24 steps) before the VAF: the two-bladed rotor's 2/rev hub moments
(about 1 deg/s in p) are not in the averaged model."""),
    ("code", """tr = heli.trim()
amp = 0.2 * np.pi / 180
def u(t, x):
    return tr.controls + np.array([0, amp, 0, 0]) * sc.doublet(t, 0.1, 0.15)
hist = hs.simulate(heli, tr.state, 1.0, u=u)
dt = hist.t[1] - hist.t[0]
z = np.zeros(lin.A.shape[0]); zs = [z]
for k in range(len(hist.t) - 1):
    du = hist.u[k] - tr.controls
    f = lambda z: lin.A @ z + lin.B @ du
    k1 = f(z); k2 = f(z + dt / 2 * k1); k3 = f(z + dt / 2 * k2); k4 = f(z + dt * k3)
    z = z + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4); zs.append(z)
zs = np.array(zs)
p_nl = hist["p"] - tr.state[hs.StateIndex.p]
plt.figure(figsize=(8, 3.5))
plt.plot(hist.t, np.degrees(p_nl), label="nonlinear"); plt.plot(hist.t, np.degrees(zs[:, ip]), "--", label="linear")
plt.xlabel("t [s]"); plt.ylabel("p [deg/s]"); plt.legend(); plt.grid(alpha=0.3)
rev = np.ones(24) / 24
v = hs.validation.vaf(np.convolve(p_nl, rev, "valid"), np.convolve(zs[:, ip], rev, "valid"))
print(f"VAF of the linear roll rate (revolution averages): {v:.1f} %")
assert v > 80.0"""),
]

BO105 = [
    ("markdown", """# Bo-105 validation against Padfield's flight tests

`helisim.bo105` builds the MBB Bo-105 from Padfield's configuration data (the
rows of `bo105_params_padfield.csv`, shipped in `helisim.data`; every value
cites its row or states its assumption). The level-flight trims from hover to
120 kn are compared with the flight-test points digitised from Padfield's
Figs. 4.6 and 4.10-4.11: the table gives the max and RMS deviation per channel,
in degrees (kW) and in percent of the (assumed) actuator range or of the
flight-test power, as the paper's Tables 2-3 do."""),
    ("code", """import numpy as np
import helisim as hs
from helisim import bo105

print(bo105.describe())"""),
    ("code", """sweep = bo105.trim_sweep()
cmp = bo105.trim_comparison(sweep)
print(cmp.table(bo105.AIMS))
fig = bo105.plot_trim_comparison(cmp, sweep)
assert cmp["theta1c_lat_cyclic"].max_abs <= 1.5
assert cmp["theta0_collective"].max_abs <= 1.65 and cmp["power_total"].max_pct <= 32"""),
    ("markdown", """## Where the model misses, and why

- **Power above 60 kn** (-10 % at 59 kn to -30 % at 99 kn) and with it the
  **collective at 100 kn** (1.55 deg low) and the **longitudinal cyclic at
  105 kn** (1.8 deg short): the model's power bucket is too deep. Missing
  physics: compressibility (the advancing tip reaches Mach 0.8; the section
  model has no drag rise) and the rotor-hub and tail-boom drag, which
  Padfield's fuselage polynomials (flat-plate area about 1.0 m^2) do not hold.
- **Pitch attitude and longitudinal cyclic at low speed** (about 1 deg): the
  main-rotor wake on the fuselage and tailplane is not modelled (the paper's
  Section 6.1 neglects downwash on the tails); the flight test shows the pitch
  rise of the wake passing the tailplane between 15 and 30 kn.
- **Lateral cyclic** (up to 1.4 deg low at 20-30 kn): the inflow's lateral
  gradient in transition and the precone of the real hub (not in the source).
- **Tail-rotor collective** (2.2 deg low in hover): no fin blockage, no tip
  loss (B_TR = 1, the source gives none), no main-rotor wake interaction.

No parameter was tuned: the values are the source's, and the assumptions are
listed by `bo105.describe()`."""),
]

SWEEPS = [
    ("markdown", """# Fig. 12's sine sweeps and VAF between model variants

The paper validates with simultaneous 0-2 Hz sine sweeps on the four controls
from hover, from V_N = 10 m/s and in steady autorotation at (6, -6) m/s, and
scores the responses by the Variance-Accounted-For (Section 7.2). Here the VAF
compares model variants a user would choose between, against the default
model (dynamic Pitt-Peters inflow, soft lag hinge): quasi-steady uniform inflow,
and the lag motion stiffened to 2/rev (`scenarios.lag_locked`)."""),
    ("code", """import numpy as np
import matplotlib.pyplot as plt
import helisim as hs
from helisim import scenarios as sc

ref = hs.Helicopter()
variants = {"uniform inflow": hs.Helicopter(inflow="uniform"),
            "lag stiffened": hs.Helicopter(sc.lag_locked(ref.params)),
            "default (check)": hs.Helicopter()}
table = {case: sc.variant_vaf(ref, variants, case) for case in sc.FIG12_CASES}
names = ("u", "v", "w", "p", "q", "r", "phi", "theta")
print(f"{'case':<14} {'variant':<16} " + " ".join(f"{n:>6}" for n in names))
for case, res in table.items():
    for lab, v in res.items():
        print(f"{case:<14} {lab:<16} " + " ".join(f"{v[n]:6.1f}" for n in names))
for case in sc.FIG12_CASES:
    assert all(v == 100.0 for v in (table[case]["default (check)"][n] for n in names))
    # the lag stiffening changes little; the inflow model matters more
    assert np.mean([table[case]["lag stiffened"][n] for n in names]) > np.mean(
        [table[case]["uniform inflow"][n] for n in names])"""),
    ("code", """fig, ax = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
for row, case in enumerate(sc.FIG12_CASES):
    for lab, h in (("dynamic inflow", ref), ("uniform inflow", variants["uniform inflow"])):
        hist = sc.sweep_response(h, case)
        ax[row, 0].plot(hist.t, np.degrees(hist["p"]), label=lab)
        ax[row, 1].plot(hist.t, np.degrees(hist["q"]), label=lab)
    ax[row, 0].set_ylabel(f"{case}\\np [deg/s]"); ax[row, 1].set_ylabel("q [deg/s]")
for a in ax.ravel():
    a.grid(alpha=0.3); a.legend(fontsize=8)
for a in ax[-1]:
    a.set_xlabel("t [s]")
fig.tight_layout()"""),
]

NOTEBOOKS.update({"05_autorotation.ipynb": AUTOROTATION, "06_linear_models.ipynb": LINEAR,
                  "07_bo105_validation.ipynb": BO105, "08_sweeps_and_model_variants.ipynb": SWEEPS})


HV = [
    ("markdown", """# The T-REX's height-velocity diagram: a Monte-Carlo study on Ray

An engine failure at every (height, forward speed) point of a 50 x 41 grid
(2050 cases, heights 0.5-60 m, speeds 0-20 m/s), each flown down by the
scripted autorotation controller (`helisim.envs.baselines.ScriptedAutorotation`:
rotor-speed hold with collective, glide-speed hold with LQR cyclic, flare,
cushion) in the `Autorotation-v0` environment, no wind or turbulence. The
study was run by `python examples/hv_diagram.py` with `helisim.distributed`
on a local Ray (two workers, one `helisim.Batch` of 128 vehicles per chunk;
56 s on the project's 2-core machine). Here we load its table, plot
it, recompute a few of its cases live to check they reproduce exactly, and
compare the shape with published height-velocity diagrams."""),
    ("code", """from pathlib import Path
import numpy as np
import pandas as pd
import matplotlib.pyplot as plt
from helisim import distributed as hd
from helisim.studies import engine_failure_chunk

# the study's table sits in the repository's examples/results (found from wherever this runs:
# notebooks/, or the documentation build's copy of the notebooks)
CSV = Path("examples") / "results" / "hv_diagram.csv"
here = Path.cwd().resolve()
table = pd.read_csv(next(d / CSV for d in (here, *here.parents) if (d / CSV).is_file()), index_col="case")
print(len(table), "cases; success rate", round(table.success.mean(), 3))
print(table.groupby("reason").size())
h, v = np.unique(table.height), np.unique(table.speed)
ok = table.pivot(index="height", columns="speed", values="success").reindex(index=h, columns=v)
fig, ax = plt.subplots(figsize=(7, 4.5))
ax.pcolormesh(v, h, ok.to_numpy(float), cmap="RdYlGn", vmin=0, vmax=1, shading="nearest")
ax.set_yscale("log"); ax.set_xlabel("forward speed at the failure [m/s]")
ax.set_ylabel("CG height at the failure [m]"); ax.set_title("green: lands; red: crash")
fig.tight_layout()"""),
    ("markdown", """## The table reproduces

A chunk is a deterministic C batch run: recomputing a sample of the study's
cases (serially here, in one `Batch`) gives the stored outcomes; on the machine
that made the table, bit for bit.  On another CPU the C library's
transcendental functions may differ in the last bit, which can flip a case
that sits right on the boundary of the avoid region, so at most one sample
case may differ."""),
    ("code", """sample = table.iloc[::173][["height", "speed", "seed"]]
again = hd.run_study(sample, engine_failure_chunk, {}, chunk_size=len(sample), backend="serial",
                     progress=False).table
same = again.success.to_numpy() == table.loc[sample.index, "success"].to_numpy()
print(f"{same.sum()} of {len(same)} sample cases give the stored outcome")
assert same.sum() >= len(same) - 1
again[["height", "speed", "success", "reason", "sink_rate"]]"""),
    ("markdown", """## Compared with published height-velocity diagrams

Published diagrams (FAA Rotorcraft Flying Handbook, Ch. 11; Johnson,
*Rotorcraft Aeromechanics*, Sect. 11.8) have two avoid regions: a *low-speed
knee* at intermediate heights, where a hovering failure is too high to cushion
on the rotor's stored energy and too low to build up autorotative descent and
flare; and a *high-speed, low-altitude* region, where there is no height to
flare the speed away before the skids touch. Everything above the knee and
outside the low corner is safe. The T-REX's diagram has the same two regions.
Its knee top lies near 30 m, about 30 rotor radii, and published full-scale
knees sit near 100-150 m, roughly 15-25 radii. The model's knee is higher in
radii; its scripted controller is simpler than a pilot. The asserts below check
the shape, not published numbers: no T-REX diagram has been published."""),
    ("code", """hover = table[table.speed == 0.0].sort_values("height")
crash_h = hover.height[~hover.success.astype(bool)]
print("hover failures crash between %.1f and %.1f m" % (crash_h.min(), crash_h.max()))
# low-speed knee: a hovering failure crashes at intermediate heights, lands below and above
assert hover.success.iloc[0] and hover.success.iloc[-1] and 5.0 < crash_h.min() < crash_h.max() < 40.0
# the knee closes with speed: at 10 m/s every height above 5 m lands
fast = table[np.isclose(table.speed, 10.0)]
assert fast[fast.height > 5.0].success.all()
# high-speed corner: low failures at 10-20 m/s crash (too fast to flare), at hover they land
low = table[table.height < 1.5]
assert not low[low.speed >= 10.0].success.any() and low[low.speed == 0.0].success.all()"""),
]
NOTEBOOKS["09_height_velocity.ipynb"] = HV

def render(cells) -> str:
    nb = build(cells)
    # stable cell ids so that regeneration is reproducible
    for i, c in enumerate(nb.cells):
        c["id"] = f"cell-{i:02d}"
    return nbformat.writes(nb) + "\n"


def main(argv=None) -> int:
    import argparse

    ap = argparse.ArgumentParser(description="write (or --check) the notebooks under notebooks/")
    ap.add_argument("--check", action="store_true", help="exit 1 if a committed notebook is stale")
    args = ap.parse_args(argv)
    stale = 0
    for name, cells in NOTEBOOKS.items():
        out = ROOT / "notebooks" / name
        text = render(cells)
        if args.check:
            if not out.exists() or out.read_text() != text:
                print(f"{out} is stale: run python tools/make_notebooks.py")
                stale = 1
        else:
            out.write_text(text)
            print(f"wrote {out}")
    return stale


if __name__ == "__main__":
    raise SystemExit(main())

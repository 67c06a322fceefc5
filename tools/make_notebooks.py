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
hist.plot(title="T-REX rigid body: roll-moment doublet");"""),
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

"""The MBB Bo-105 preset: Padfield's configuration data as a helisim model.

:func:`values` maps every helisim parameter to its Bo-105 value and to where
that value comes from: a row of ``bo105_params_padfield.csv`` (shipped in
:mod:`helisim.data`, provenance in its SOURCES.md; the value is READ from the
row, not copied here), or an assumption stated in words where the source has
nothing.  :meth:`helisim.Params.bo105` builds the parameters from it,
:func:`airfoil` the main-rotor section model, :func:`helicopter` the whole
vehicle.  ``python -c "import helisim.bo105 as b; print(b.describe())"``
prints the table with the sources.

Modelling choices (documented, not from the source):

- Hingeless rotor: Padfield's (and HEROES's) centre-spring equivalent, flap
  hinge at the hub centre (e = 0) with the spring K_beta = 113330 N m/rad.
  With helisim's uniform blade, I_beta = M_bl R^2 / 3, so M_bl is chosen to
  give Padfield's I_beta = 231.7 kg m^2 (Lock number 5.07 at rho = 1.225);
  the model's flap frequency is then sqrt(1 + K_beta / (I_beta Omega^2)) =
  1.117/rev, the source's lambda_beta (tests/test_bo105.py checks it in a
  free-flapping simulation).  The real blade (40.2 kg, HEROES) is not
  uniform; its first moment is not used.
- Lag: the source gives no lag data (Padfield's model has no lag degree of
  freedom).  A centre lag spring and damper give the soft-in-plane
  frequency 0.65/rev with 10 % critical damping, ASSUMED (a value typical of
  the Bo-105's soft-in-plane hub; it does not enter trim averages beyond the
  small lag angle).
- Section: linear lift with Padfield's a_0 = 6.113 /rad and HEROES's drag
  polynomial cd = 0.0074 + 0.00961 alpha + 0.29395 alpha^2 up to 10 deg,
  where a_0 alpha meets the NACA 0015 data; beyond, the NACA 0015
  Sheldahl & Klimas table at Re = 2e6 (the Bo-105's Re at 0.75 R is 3e6).
  No compressibility (the advancing tip reaches M 0.8 at 120 kn).
- No tip loss (B = 1): the source gives no factor (row main_rotor_tip_loss_factor).
- Fuselage: the shipped Bo-105 table (helisim/data/fuselage_bo105.csv,
  unscaled), on S_p = 7.5 m^2 and l_f = 8.56 m, acting at the CG.
- Actuator ranges and rates, skids, engine dynamics: not in the source;
  assumed values below say so.  Deviations in percent of actuator range use
  these assumed ranges.
"""
from __future__ import annotations

import math

DEG = math.pi / 180.0

#: Lag assumptions (not in the source): frequency ratio and damping ratio.
LAG_FREQUENCY = 0.65
LAG_DAMPING = 0.10
#: Angle [deg] up to which the source's linear lift and drag polynomial are used.
SECTION_JOIN_DEG = 10.0


def _row(name):
    return ("row", name)


def _assume(text):
    return ("assumption", text)


def _spec():
    """name -> (source, value or None to read the row's value, transform)."""
    I_beta = ("row", "main_rotor_blade_flap_inertia")
    return {
        # environment
        "rho": (_assume("ISA sea level 1.225 kg/m^3, the density of the source's derived rows"), 1.225),
        "T_static": (_assume("ISA sea level 288.15 K"), 288.15),
        "gamma_air": (_assume("1.4"), 1.4),
        "R_air": (_assume("287.05 J/(kg K)"), 287.05),
        "g": (_assume("9.8 m/s^2, the value HEROES uses for the weight (row aircraft_mass note)"), 9.8),
        "mu_air": (_assume("ISA sea level 1.7894e-5 Pa s"), 1.7894e-5),
        # vehicle
        "mass": (_row("aircraft_mass"), None),
        "I_xx": (_row("roll_inertia"), None),
        "I_yy": (_row("pitch_inertia"), None),
        "I_zz": (_row("yaw_inertia"), None),
        "I_yz": (_row("product_of_inertia_yz"), None),
        "I_xz": (_row("roll_yaw_product_of_inertia"), None),
        "I_xy": (_row("product_of_inertia_xy"), None),
        "x_fus": (_assume("fuselage loads act at the CG (Padfield's polynomials are about the CG)"), 0.0),
        "y_fus": (_assume("as x_fus"), 0.0),
        "z_fus": (_assume("as x_fus"), 0.0),
        # actuators (not in the source)
        "theta_0_min": (_assume("collective range 0..20 deg"), 0.0),
        "theta_0_max": (_assume("collective range 0..20 deg"), 20.0 * DEG),
        "theta_1c_min": (_assume("lateral cyclic +-10 deg"), -10.0 * DEG),
        "theta_1c_max": (_assume("lateral cyclic +-10 deg"), 10.0 * DEG),
        "theta_1s_min": (_assume("longitudinal cyclic +-10 deg"), -10.0 * DEG),
        "theta_1s_max": (_assume("longitudinal cyclic +-10 deg"), 10.0 * DEG),
        "theta_TR_min": (_assume("tail-rotor collective -10..25 deg"), -10.0 * DEG),
        "theta_TR_max": (_assume("tail-rotor collective -10..25 deg"), 25.0 * DEG),
        "theta_0_rate_max": (_assume("40 deg/s"), 40.0 * DEG),
        "theta_1c_rate_max": (_assume("40 deg/s"), 40.0 * DEG),
        "theta_1s_rate_max": (_assume("40 deg/s"), 40.0 * DEG),
        "theta_TR_rate_max": (_assume("60 deg/s"), 60.0 * DEG),
        "actuator_bandwidth": (_assume("hydraulic boost, 20 rad/s"), 20.0),
        # main rotor
        "Gamma": (_row("main_rotor_rotation_sense"), None),
        "N_b": (_row("main_rotor_number_of_blades"), None),
        "Omega_nom": (_row("main_rotor_speed"), None),
        "R_rot": (_row("main_rotor_radius"), None),
        "M_bl": (("derived", "3 I_beta / R^2: the uniform blade with the source's I_beta "
                  "(row main_rotor_blade_flap_inertia)"), None),
        "K_S_beta": (_row("main_rotor_flap_hinge_spring"), None),
        "K_D_beta": (_assume("no flap damper (none in the source)"), 0.0),
        "K_S_zeta": (("derived", f"assumed lag frequency {LAG_FREQUENCY}/rev: "
                      "nu^2 I_beta Omega^2 (centre lag spring)"), None),
        "K_D_zeta": (("derived", f"assumed lag damping {LAG_DAMPING:.0%} of critical: "
                      "2 zeta nu Omega I_beta"), None),
        "e_P": (_row("main_rotor_flap_hinge_offset_model"), None),
        "e_L": (_row("main_rotor_flap_hinge_offset_model"), None),
        "e_F": (_row("main_rotor_flap_hinge_offset_model"), None),
        "r_c": (_assume("no root cut-out (none in the source)"), 0.0),
        "c_bl": (_row("main_rotor_blade_chord"), None),
        "theta_wash": (_row("main_rotor_blade_linear_twist"), None),
        "y_G_bl": (("derived", "R / 2, the uniform blade (HEROES x_GB = 2.445 m is close)"), None),
        "psi_PA": (_assume("no swashplate phase (none in the source)"), 0.0),
        "beta_P": (_assume("no precone (none in the source)"), 0.0),
        "K_theta_beta": (_assume("no pitch-flap coupling (none in the source)"), 0.0),
        "K_theta_zeta": (_assume("no pitch-lag coupling (none in the source)"), 0.0),
        "B_tip": (("row-NA", "main_rotor_tip_loss_factor: NA in the source, B = 1 (no tip loss)"), 1.0),
        "x_H": (_row("main_rotor_hub_x_rel_cg"), None),
        "y_H": (_row("main_rotor_hub_y_rel_cg"), None),
        "z_H": (_row("main_rotor_hub_z_rel_cg"), None),
        # tail rotor
        "N_b_TR": (_row("tail_rotor_number_of_blades"), None),
        "Omega_TR_nom": (_row("tail_rotor_speed"), None),
        "R_TR": (_row("tail_rotor_radius"), None),
        "delta3_TR": (("row-NA", "tail_rotor_delta3: NA in the source, 0"), 0.0),
        "theta_bias_TR": (_assume("no bias"), 0.0),
        "dbeta0_dT_TR": (_assume("rigid tail rotor (row tail_rotor_flap_stiffness_heroes)"), 0.0),
        "b_t1": (_assume("the T-REX value (the blockage is not modelled in the core)"), 0.927),
        "v_bl": (_assume("the T-REX value (not modelled)"), 20.0),
        "c_TR": (_row("tail_rotor_blade_chord"), None),
        "B_TR": (_assume("no tip loss (none in the source)"), 1.0),
        "cl_alpha_TR": (_row("tail_rotor_blade_lift_curve_slope"), None),
        "CD_TR": (_row("tail_rotor_profile_drag_delta0"), None),
        "x_TR": (_row("tail_rotor_hub_x_rel_cg"), None),
        "y_TR": (_row("tail_rotor_hub_y_rel_cg"), None),
        "z_TR": (_row("tail_rotor_hub_z_rel_cg"), None),
        # engine
        "P_max": (("derived", "2 engines x take-off power (rows number_of_engines, "
                   "engine_takeoff_power_per_engine)"), None),
        "tau_p": (_assume("1 s shaft-power decay after a failure (a turbine spooling down)"), 1.0),
        "tau_engine": (_assume("0.5 s turbine response"), 0.5),
        "k_gov": (_assume("the T-REX governor gain 5 1/s"), 5.0),
        # fuselage
        "S_ref_fus": (_row("fuselage_plan_reference_area"), None),
        "L_ref_fus": (_row("fuselage_reference_length"), None),
        # tails
        "S_HT": (_row("tailplane_area_total"), None),
        "x_HT": (_row("tailplane_x_rel_cg"), None),
        "y_HT": (_assume("the two halves (y = +-0.969 m) as one surface on the centreline"), 0.0),
        "z_HT": (_row("tailplane_z_rel_cg"), None),
        "cl_alpha_HT": (_row("tailplane_lift_curve_slope"), None),
        "S_VT": (_row("fin_area"), None),
        "x_VT": (_row("fin_x_rel_cg"), None),
        "y_VT": (_row("fin_y_rel_cg"), None),
        "z_VT": (_row("fin_z_rel_cg"), None),
        "cl_alpha_VT": (_row("fin_lift_curve_slope"), None),
        "cd0_tail": (_assume("0: the source's tail surfaces have no drag (rows *_lift_coefficient_cap)"), 0.0),
        "cd90_tail": (_assume("flat plate 1.2 (Hoerner), post-stall only"), 1.2),
        # skids (not in the source): a skid gear of the Bo-105's size
        "skid_x_front": (_assume("1.2 m ahead of the CG"), 1.2),
        "skid_x_rear": (_assume("1.4 m behind the CG"), -1.4),
        "skid_y": (_assume("1.1 m either side"), 1.1),
        "skid_z": (_assume("1.2 m below the CG"), 1.2),
        "k_skid": (_assume("5 cm static deflection: m g / 4 / 0.05"), 2200 * 9.8 / 4 / 0.05),
        "c_skid": (_assume("damping ratio 0.7 per skid end"), 1.4 * math.sqrt(2200 * 9.8 / 4 / 0.05 * 550)),
        "mu_skid": (_assume("0.5"), 0.5),
        "v_slip_skid": (_assume("0.05 m/s"), 0.05),
        "crash_speed": (_assume("3 m/s (10 ft/s, a common skid design sink rate)"), 3.0),
        # geometry the T-REX does not need
        "gamma_s": (_row("shaft_forward_tilt"), None),
        "i_HT": (_row("tailplane_incidence"), None),
        "i_VT": (_row("fin_incidence"), None),
        "cant_TR": (_row("tail_rotor_cant_angle"), None),
        # rotor-body coupling (issue 9)
        "tail_rotor_drive": (_assume("1: the main rotor drives the tail rotor through the gearbox"), 1),
        "I_hub": (_assume("100 kg m^2: hub, main gear and the two turbines' power sections referred "
                          "to the rotor shaft (gear ratio 6016/424 rpm, row engine_output_shaft_speed), "
                          "not in the source"), 100.0),
    }


def values() -> dict:
    """{parameter: (value, source)} for the Bo-105; ``source`` is "row <quantity> (line L)"
    of bo105_params_padfield.csv, "derived: ..." or "assumption: ...")."""
    from . import data

    rows = data.bo105_params_table()

    def get(q):
        return rows[q].value

    out = {}
    for name, (src, v) in _spec().items():
        kind, what = src
        if kind == "row":
            r = rows[what]
            v = r.value if v is None else v
            if math.isnan(v):
                raise data.ReferenceDataError(f"bo105_params_padfield.csv, line {r.line}: {what} is NA")
            out[name] = (v, f"row {what} (line {r.line})")
        elif kind == "row-NA":
            out[name] = (v, f"row {what}")
        elif kind == "derived":
            out[name] = (None, f"derived: {what}")
        else:
            out[name] = (v, f"assumption: {what}")
    Ib, Om, R = get("main_rotor_blade_flap_inertia"), get("main_rotor_speed"), get("main_rotor_radius")
    derived = {
        "M_bl": 3.0 * Ib / R ** 2,
        "K_S_zeta": LAG_FREQUENCY ** 2 * Ib * Om ** 2,
        "K_D_zeta": 2.0 * LAG_DAMPING * LAG_FREQUENCY * Om * Ib,
        "y_G_bl": R / 2.0,
        "P_max": get("number_of_engines") * get("engine_takeoff_power_per_engine"),
    }
    for k, v in derived.items():
        out[k] = (v, out[k][1])
    for k in ("Gamma", "N_b", "N_b_TR", "tail_rotor_drive"):
        out[k] = (int(out[k][0]), out[k][1])
    return out


def describe() -> str:
    """The Bo-105 parameters with their sources, one per line."""
    return "\n".join(f"{k:<18} {v!r:>22}  {s}" for k, (v, s) in values().items())


def airfoil():
    """The Bo-105 main-rotor section model as an :class:`helisim.airfoil.AirfoilTable`.

    |alpha| <= 10 deg: c_l = a_0 alpha (a_0 = 6.113 /rad, row
    main_rotor_blade_lift_curve_slope), c_d = d_0 + d_1 alpha + d_2 alpha^2
    (rows main_rotor_profile_drag_delta0, main_rotor_section_drag_cd1_heroes,
    main_rotor_section_drag_cd2_heroes); beyond, the NACA 0015 table at
    Re = 2e6 (post-stall data; the source has no section table).  c_m = 0.
    """
    import numpy as np

    from . import data
    from .airfoil import AirfoilTable

    rows = data.bo105_params_table()
    a0 = rows["main_rotor_blade_lift_curve_slope"].value
    d0 = rows["main_rotor_profile_drag_delta0"].value
    d1 = rows["main_rotor_section_drag_cd1_heroes"].value
    d2 = rows["main_rotor_section_drag_cd2_heroes"].value
    base = AirfoilTable.naca0015()
    r = int(np.argmin(np.abs(base.re - 2e6)))
    a_deg = np.array(base.alpha_deg)
    cl, cd = np.array(base.cl[r]), np.array(base.cd[r])
    inner = np.abs(a_deg) <= SECTION_JOIN_DEG
    a = np.deg2rad(a_deg[inner])
    cl[inner] = a0 * a
    cd[inner] = d0 + d1 * a + d2 * a * a
    meta = {"source": "Bo-105 (Padfield a_0 = 6.113 /rad; HEROES drag polynomial 0.0074 + 0.00961 a + "
                      "0.29395 a^2) for |alpha| <= 10 deg; NACA 0015 Sheldahl & Klimas Re 2e6 beyond",
            "cm": "zero (no data)"}
    return AirfoilTable("Bo-105 section (Padfield/HEROES + NACA 0015 post-stall)", [base.re[r]], a_deg,
                        cl[None, :], cd[None, :], None, meta=meta)


def helicopter(**kwargs):
    """The Bo-105 as a :class:`helisim.Helicopter` (Padfield parameters, its section model and the
    unscaled fuselage table); keyword arguments go to :class:`~helisim.Helicopter`."""
    from .fuselage import FuselageTable
    from .helicopter import Helicopter
    from .params import Params

    kwargs.setdefault("airfoil", airfoil())
    kwargs.setdefault("fuselage", FuselageTable.bo105())
    return Helicopter(Params.bo105(), **kwargs)


# ------------------------------------------------------------ trim vs flight test
KNOT = 0.514444   # m/s
#: Flight-test quantity -> (model quantity, unit).  Angles in deg, power in kW.
TRIM_CHANNELS = {
    "theta0_collective": ("theta_0", "deg"),
    "theta1s_long_cyclic": ("theta_1s", "deg"),
    "theta1c_lat_cyclic": ("theta_1c", "deg"),
    "theta0tr_tail_collective": ("theta_TR", "deg"),
    "Theta_fuselage_pitch": ("theta", "deg"),
    "power_total": ("power_total", "kW"),
}
#: The aims of issue 12: max |deviation| [deg] of collective, cyclics, pitch; power [% of flight test].
AIMS = {"theta0_collective": 1.5, "theta1s_long_cyclic": 1.5, "theta1c_lat_cyclic": 1.5,
        "Theta_fuselage_pitch": 1.5, "power_total": 10.0}


def total_power(trim_result, rows=None) -> float:
    """Engine power [W] of a trim: main- and tail-rotor power plus the transmission losses of
    rows transmission_loss_fraction_main_rotor (12 %) and ..._tail_rotor (7 %) (HEROES values)."""
    from . import data

    rows = rows or data.bo105_params_table()
    e_mr = rows["transmission_loss_fraction_main_rotor"].value
    e_tr = rows["transmission_loss_fraction_tail_rotor"].value
    return (1.0 + e_mr) * trim_result.power + (1.0 + e_tr) * trim_result.power_TR


def trim_sweep(speeds_kn=None, *, heli=None, altitude: float = 500.0, progress: bool = False):
    """Level-flight trims of the Bo-105 at ``speeds_kn`` (default 0..120 kn every 5 kn),
    out of ground effect (``altitude`` [m]); a :class:`helisim.TrimSweep` along V_N [m/s]."""
    import numpy as np

    from .trim import trim_sweep as _sweep

    speeds = np.arange(0.0, 120.0 + 1e-9, 5.0) if speeds_kn is None else np.asarray(speeds_kn, float)
    heli = heli or helicopter()
    return _sweep(heli, "V_N", speeds * KNOT, progress=progress, altitude=altitude)


def model_channels(sweep) -> dict:
    """{flight-test quantity: (airspeed [kn], model value [deg or kW])} of a Bo-105 trim sweep."""
    import numpy as np

    from . import data

    rows = data.bo105_params_table()
    v = sweep.values / KNOT
    out = {}
    for q, (name, unit) in TRIM_CHANNELS.items():
        if name == "power_total":
            y = np.array([total_power(r, rows) for r in sweep.results]) / 1e3
        else:
            y = sweep[name] / DEG
        out[q] = (v, y)
    return out


def actuator_ranges(params=None) -> dict:
    """Actuator range [deg] of each control channel (the ASSUMED Bo-105 limits, see :func:`values`)."""
    from .params import Params

    p = params or Params.bo105()
    return {"theta0_collective": (p.theta_0_max - p.theta_0_min) / DEG,
            "theta1s_long_cyclic": (p.theta_1s_max - p.theta_1s_min) / DEG,
            "theta1c_lat_cyclic": (p.theta_1c_max - p.theta_1c_min) / DEG,
            "theta0tr_tail_collective": (p.theta_TR_max - p.theta_TR_min) / DEG}


def trim_comparison(sweep=None, **kwargs):
    """The Bo-105 trims against Padfield's flight tests: a :class:`helisim.validation.TrimComparison`
    (deviations in deg or kW; percent of the actuator range, or of the flight-test power).
    ``sweep``: a :func:`trim_sweep` result (computed with ``kwargs`` when omitted)."""
    from . import data
    from .validation import trim_deviations

    sweep = sweep if sweep is not None else trim_sweep(**kwargs)
    ft = data.bo105_flight_test()
    ref = {q: (ft[q].airspeed_kn, ft[q].value) for q in TRIM_CHANNELS}
    return trim_deviations(model_channels(sweep), ref, ranges=actuator_ranges(),
                           relative=("power_total",), units={q: u for q, (_, u) in TRIM_CHANNELS.items()},
                           x_name="airspeed [kn]")


def plot_trim_comparison(comparison, sweep, path=None):
    """One panel per channel: model trims (line) and flight test (markers) against airspeed [kn]."""
    import matplotlib

    if path is not None:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from . import data

    ft = data.bo105_flight_test()
    model = model_channels(sweep)
    fig, axes = plt.subplots(2, 3, figsize=(14, 7.5), sharex=True)
    for ax, q in zip(axes.ravel(), TRIM_CHANNELS):
        c = comparison[q]
        ax.plot(*model[q], "-", color="C0", label="helisim")
        ax.plot(ft[q].airspeed_kn, ft[q].value, "o", color="C3", mfc="none",
                label=f"flight test ({ft[q].figure.split(' p.')[0]})")
        pct = f"{c.max_pct:.1f} %" if c.max_pct is not None else "-"
        ax.set_title(f"{q}: max |dev| {c.max_abs:.2f} {c.unit} ({pct})", fontsize=9)
        ax.set_ylabel(f"{TRIM_CHANNELS[q][0]} [{c.unit}]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("airspeed [kn]")
    fig.suptitle("Bo-105 level-flight trim: helisim vs Padfield's flight tests")
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig

"""TimeHistory.to_dataframe, ground contact / crash / sink rate in histories, simulate(stop_on=...)."""
from __future__ import annotations

import numpy as np
import pytest

import helisim as hs
from helisim.state import StateIndex as S


@pytest.fixture(scope="module")
def dropper():
    """The T-REX rigid body with skids: it falls from 0.5 m (skids 0.25 m below the CG)."""
    comps = {**hs.Helicopter.RIGID_BODY_ONLY, "ground_contact": True}
    return hs.Helicopter(components=comps)


def test_free_fall_sink_rate_and_ground_contact(dropper):
    x0 = dropper.initial_state(altitude=0.5)
    hist = hs.simulate(dropper, x0, 0.5, record_every=2)
    # free fall until the skids (0.25 m below the CG) touch after 0.25 m: t = sqrt(2 h / g)
    g = dropper.params.g
    t_touch = np.sqrt(2 * 0.25 / g)
    before = hist.t < t_touch - 0.01
    np.testing.assert_allclose(hist.sink_rate[before], g * hist.t[before], rtol=1e-9, atol=1e-12)
    assert np.all(hist.ground["ground_contacts"][before] == 0)
    first = np.argmax(hist.ground["ground_contacts"] > 0)
    # contact within one recorded interval (2 steps) after the analytic touchdown
    assert t_touch <= hist.t[first] <= t_touch + 2 * dropper.dt_default + 1e-12
    assert hist.ground["ground_contacts"][first] == 4            # level: all four skid ends
    # touchdown at g t = 2.2 m/s > crash_speed 2 m/s: a crash
    assert hist.ground["contact_sink_rate"][first] == pytest.approx(g * t_touch, rel=0.05)
    assert hist.crashed


def test_stop_on_ground_contact_and_callable(dropper):
    x0 = dropper.initial_state(altitude=0.5)
    hist = hs.simulate(dropper, x0, 2.0, stop_on="ground_contact")
    assert hist.stop_reason == "ground_contact" and hist.t[-1] < 0.3
    assert hist.ground["ground_contacts"][-1] > 0 and np.all(hist.ground["ground_contacts"][:-1] == 0)

    def below_40cm(t, x):
        return -x[S.x_Z] < 0.4

    h2 = hs.simulate(dropper, x0, 2.0, stop_on=below_40cm)
    assert h2.stop_reason == "below_40cm" and h2.altitude[-1] < 0.4 <= h2.altitude[-2]
    full = hs.simulate(dropper, x0, 0.05)
    assert full.stop_reason is None


def test_stop_on_errors(heli):
    x0 = heli.initial_state(altitude=5.0)
    with pytest.raises(ValueError, match="stop_on"):
        hs.simulate(heli, x0, 0.1, stop_on="landing")
    with pytest.raises(ValueError, match="needs the skids"):
        hs.simulate(heli, x0, 0.1, stop_on="crash")


def test_to_dataframe(heli):
    import pandas as pd   # the optional "dataframe" extra, also in the "test" extra
    x0 = heli.initial_state(altitude=30.0)
    hist = hs.simulate(heli, x0, 0.05, record_loads=True)
    df = hist.to_dataframe()
    assert isinstance(df, pd.DataFrame) and df.index.name == "t" and len(df) == len(hist.t)
    np.testing.assert_array_equal(df["theta"].to_numpy(), hist["theta"])
    np.testing.assert_array_equal(df["theta_0"].to_numpy(), hist.u[:, 0])
    np.testing.assert_array_equal(df["F_MR_z"].to_numpy(), hist.loads["F_MR"][:, 2])
    np.testing.assert_array_equal(df["thrust"].to_numpy(), hist.loads["thrust"])
    assert "sink_rate" in df and "ground_contacts" not in df   # no skids on the default model

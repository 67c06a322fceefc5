"""Trim, periodic averaging and blade kinematics used from C alone
(tests/c/test_trim_capi.c), and the same hover trim through Python."""
from __future__ import annotations

import re
import subprocess

import numpy as np
import pytest

import helisim as hs
from cbuild import ROOT, build, compiler, core_sources

pytestmark = pytest.mark.skipif(compiler() is None, reason="no C compiler on this machine (set $CC)")


def test_trim_from_c_matches_python(tmp_path):
    exe = build(tmp_path / "test_trim_capi",
                core_sources() + [ROOT / "tests" / "c" / "test_trim_capi.c"])
    proc = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    m = re.search(r"^(\d+) passed, (\d+) failed$", proc.stdout, re.M)
    assert m is not None and int(m.group(2)) == 0 and int(m.group(1)) >= 14, proc.stdout
    c = {k: float(v) for k, v in re.findall(r"^(\w+)=(\S+)$", proc.stdout, re.M)}
    tr = hs.Helicopter().trim()
    # the binding passes the same defaults (30 m, 8 settling revolutions, tol 1e-4): the
    # same iterations on the same machine give the same numbers to round-off
    py = dict(zip(("theta_0", "theta_1c", "theta_1s", "theta_TR"), tr.controls))
    py.update(phi=tr.phi, theta=tr.theta, power=tr.power)
    for k, v in py.items():
        np.testing.assert_allclose(c[k], v, rtol=1e-9, atol=1e-12, err_msg=k)

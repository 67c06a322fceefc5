"""``render_mode="rgb_array"``: a matplotlib (Agg) picture of one vehicle.

Three panels: side view (pitch attitude, fuselage and skids, main-rotor disc
tilted by the pitch and the longitudinal tip-path-plane tilt), rear view
(roll and the lateral disc tilt, drawn as -beta_1s: the sign of the
lateral tilt is not checked against the rotor's rotation direction), and the ground track (north-east
trajectory since the episode start, heading arrow) with height, rotor speed
and time written on it.  The disc tilt comes from
:meth:`helisim.Helicopter.loads` (``beta_1c``, ``beta_1s``); it is drawn
exaggerated 3x so that it can be seen.
"""
from __future__ import annotations

import numpy as np

from helisim.state import StateIndex as S

TILT_GAIN = 3.0


class Renderer:
    """Draws frames for one environment of a :class:`helisim.envs._sim.Sim`."""

    def __init__(self, width: int = 720, height: int = 300) -> None:
        import matplotlib

        matplotlib.use("Agg", force=False)
        from matplotlib.figure import Figure
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        self.fig = Figure(figsize=(width / 100, height / 100), dpi=100)
        self.canvas = FigureCanvasAgg(self.fig)
        self.ax = [self.fig.add_subplot(1, 3, k + 1) for k in range(3)]
        self.track: list = []

    def clear_track(self) -> None:
        self.track = []

    def record(self, x) -> None:
        self.track.append((x[S.x_N], x[S.x_E]))

    @staticmethod
    def _rot(pts, a):
        c, s = np.cos(a), np.sin(a)
        return pts @ np.array([[c, s], [-s, c]])

    def draw(self, sim, i: int) -> np.ndarray:
        """An (H, W, 3) uint8 image of environment ``i`` of ``sim``."""
        x = sim.x[i]
        P = sim.P
        L = sim.heli.loads(x, sim.controls[i], wind=sim.wind_mean[i] + sim.gust[i],
                           engine_failed=bool(sim.engine_failed_mask() is not None))
        R = P.R_rot
        h = -x[S.x_Z] - P.skid_z
        ax_side, ax_rear, ax_top = self.ax
        for a in self.ax:
            a.cla()
        # side view: x forward to the right, up positive; pitch nose-up rotates counter-clockwise
        body = np.array([[0.45, 0.0], [-0.2, 0.05], [-1.1, 0.08]])
        skid = np.array([[P.skid_x_front + 0.08, -P.skid_z], [P.skid_x_rear - 0.05, -P.skid_z]])
        disc_side = np.array([[-R, 0.3], [R, 0.3]])
        th = x[S.theta]
        for a, pts, style in ((ax_side, body, "k-"), (ax_side, skid, "k-")):
            q = self._rot(pts, th)
            a.plot(q[:, 0], q[:, 1] + h, style, lw=3)
        # beta_1c > 0: blades up over the tail (azimuth 0), the disc tilts nose down
        tilt = th - TILT_GAIN * L["beta_1c"]
        q = self._rot(disc_side - [0, 0.3], tilt) + self._rot(np.array([[0.0, 0.3]]), th)
        ax_side.plot(q[:, 0], q[:, 1] + h, "b-", lw=2)
        ax_side.axhline(0.0, color="saddlebrown", lw=2)
        ax_side.set_xlim(-1.5, 1.5)
        ax_side.set_ylim(min(-0.3, h - 1.5), max(1.5, h + 1.5))
        ax_side.set_title(f"side: theta {np.degrees(th):+.1f} deg", fontsize=9)
        # rear view: y right to the right, up positive; roll right wing down = clockwise
        ph = x[S.phi]
        rear = np.array([[-0.1, 0.0], [0.1, 0.0]])
        skids = np.array([[-P.skid_y, -P.skid_z], [P.skid_y, -P.skid_z]])
        for pts, style in ((rear, "k-"), (skids, "k-")):
            q = self._rot(pts, -ph)
            ax_rear.plot(q[:, 0], q[:, 1] + h, style, lw=3)
        q = self._rot(np.array([[-R, 0.0], [R, 0.0]]), -ph - TILT_GAIN * L["beta_1s"]) \
            + self._rot(np.array([[0.0, 0.3]]), -ph)
        ax_rear.plot(q[:, 0], q[:, 1] + h, "b-", lw=2)
        ax_rear.axhline(0.0, color="saddlebrown", lw=2)
        ax_rear.set_xlim(-1.5, 1.5)
        ax_rear.set_ylim(min(-0.3, h - 1.5), max(1.5, h + 1.5))
        ax_rear.set_title(f"rear: phi {np.degrees(ph):+.1f} deg", fontsize=9)
        # ground track
        tr = np.array(self.track) if self.track else np.array([[x[S.x_N], x[S.x_E]]])
        ax_top.plot(tr[:, 1], tr[:, 0], "g-")
        ax_top.plot([x[S.x_E]], [x[S.x_N]], "ko")
        ps = x[S.psi]
        ax_top.arrow(x[S.x_E], x[S.x_N], 2 * np.sin(ps), 2 * np.cos(ps), head_width=0.6, color="k")
        span = max(10.0, np.abs(tr).max() + 3.0)
        ax_top.set_xlim(-span, span)
        ax_top.set_ylim(-span, span)
        ax_top.set_aspect("equal")
        ax_top.set_xlabel("east [m]", fontsize=8)
        ax_top.set_ylabel("north [m]", fontsize=8)
        ax_top.set_title(f"h {h:.1f} m  Omega {x[S.Omega] / P.Omega_nom:.2f}  t {sim.t[i]:.2f} s",
                         fontsize=9)
        for a in self.ax:
            a.tick_params(labelsize=7)
        self.fig.tight_layout()
        self.canvas.draw()
        return np.asarray(self.canvas.buffer_rgba())[..., :3].copy()

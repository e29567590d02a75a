"""A controller written in Python: flotilla's ``formation_pd`` (a virtual structure), line
for line, run through the same Rust runner as the bundled one.

Each vehicle owns a slot fixed in the frame of the load's *reference* pose; a PD law on the
slot gives a desired force, of which the vehicle thrusts the part along its hull (with
feedforward of the nominal cable tension, its drag and the slot's acceleration), and it heads
along the slot's velocity corrected by the position error. Floating-point operations are done
in the order of ``src/control/formation_pd.rs``, so the run matches the Rust controller's
(``python examples/python/pd_controller.py`` prints both).
"""

import math
from typing import Any, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

import flotilla


def wrap_angle(a: float) -> float:
    """(-pi, pi], as the Rust code computes it."""
    r = math.fmod(a + math.pi, math.tau)
    if r < 0.0:
        r += math.tau
    r -= math.pi
    return r + math.tau if r <= -math.pi else r


def default_cable_angles(n: int) -> List[float]:
    spread = math.radians(30.0 if n <= 2 else 35.0)
    if n == 1:
        return [0.0]
    return [spread - 2.0 * spread * i / (n - 1.0) for i in range(n)]


class FormationPd:
    """``formation_pd`` with its default gains; ``update`` returns (N, 2) force/torque."""

    def __init__(
        self,
        omega_n: float = 1.2,
        zeta: float = 1.0,
        heading_omega_n: float = 4.0,
        heading_zeta: float = 1.0,
        cable_angles: Optional[List[float]] = None,
    ) -> None:
        self.wn, self.z = omega_n, zeta
        self.hwn, self.hz = heading_omega_n, heading_zeta
        self.cable_angles = cable_angles

    def reset(self, plant: Any, seed: int) -> None:
        self.plant = plant
        n = len(plant.vehicles)
        angles = self.cable_angles or default_cable_angles(n)
        self.slots: List[Tuple[float, float, float]] = []
        for v, phi in zip(plant.vehicles, angles):
            c, s = math.cos(phi), math.sin(phi)
            ax, ay = v.vehicle_attach
            lx, ly = v.load_attach
            # centre = attach + L u(phi) - R(phi) vehicle_attach
            wx = (lx + v.cable_length * c) - (c * ax + -s * ay)
            wy = (ly + v.cable_length * s) - (s * ax + c * ay)
            self.slots.append((wx, wy, phi))
        self.held: List[Any] = [None] * n
        self.out = np.zeros((n, 2))

    def update(self, obs: Any) -> npt.NDArray[np.float64]:
        for i, m in enumerate(obs.vehicles):
            if m is not None:
                self.held[i] = m
        r = obs.reference
        for i, m in enumerate(self.held):
            self.out[i] = (0.0, 0.0) if m is None else self.command(i, m, r)
        return self.out

    def command(self, i: int, m: Any, r: Any) -> Tuple[float, float]:
        p = self.plant
        n = float(max(len(p.vehicles), 1))
        ld = p.load.drag
        v = r.speed
        tow = p.load.mass * r.speed_rate + ld.xu * v + ld.xuu * abs(v) * v
        s, c = math.sin(r.heading), math.cos(r.heading)
        wn, z, hwn, hz = self.wn, self.z, self.hwn, self.hz
        veh = p.vehicles[i]
        wx, wy, phi = self.slots[i]
        rwx, rwy = c * wx + -s * wy, s * wx + c * wy
        psx, psy = r.position[0] + rwx, r.position[1] + rwy
        tr, ta = r.turn_rate, r.turn_accel
        vsx, vsy = r.velocity[0] + tr * -rwy, r.velocity[1] + tr * rwx
        tr2 = tr * tr
        asx = (r.acceleration[0] + ta * -rwy) - tr2 * rwx
        asy = (r.acceleration[1] + ta * rwx) - tr2 * rwy
        cp, sp = math.cos(phi), math.sin(phi)
        cdx, cdy = c * cp + -s * sp, s * cp + c * sp
        tension = tow / (n * max(math.cos(phi), 0.2))
        mass = veh.body.mass
        x, y, heading, vx, vy, yaw_rate = m[0], m[1], m[2], m[3], m[4], m[5]
        hc, hs = math.cos(heading), math.sin(heading)
        u = vx * hc + vy * hs
        d = veh.body.drag
        dmag = d.xu * u + d.xuu * abs(u) * u
        k1, k2 = 2.0 * z * wn, wn * wn
        fx = mass * ((asx + k1 * (vsx - vx)) + k2 * (psx - x)) + tension * cdx + dmag * hc
        fy = mass * ((asy + k1 * (vsy - vy)) + k2 * (psy - y)) + tension * cdy + dmag * hs
        g = wn / (2.0 * z)
        vdx, vdy = vsx + g * (psx - x), vsy + g * (psy - y)
        theta_d = math.atan2(vdy, vdx) if math.hypot(vdx, vdy) > 1e-3 else r.heading
        e = wrap_angle(heading - theta_d)
        alpha = -2.0 * hz * hwn * (yaw_rate - tr) - hwn * hwn * e
        force = fx * hc + fy * hs
        torque = veh.body.inertia * alpha + d.nr * yaw_rate + d.nrr * abs(yaw_rate) * yaw_rate
        return force, torque


KEYS = ["tracking_rms_settled_m", "tracking_rms_m", "tracking_max_m", "heading_rms_rad", "peak_tension_n", "mean_tension_n", "thrust_effort_ns"]


def main() -> None:
    world = flotilla.load_world("paper_tank")
    ours = flotilla.run(world, FormationPd())
    theirs = flotilla.run(world, "formation_pd")
    for k in KEYS:
        a, b = ours.get(k), theirs.get(k)
        rel = abs(a - b) / max(abs(b), 1e-300) if isinstance(a, float) and isinstance(b, float) else None
        print(f"{k:28s} python {a!r:>24}  rust {b!r:>24}  relative difference {rel}")
    print("termination", ours["termination"], theirs["termination"])


if __name__ == "__main__":
    main()

"""MigFlow 1.4 on the dropped block of `cases/stress/drop_block.toml`, for
`benches/drop_block.rs`: the same grains (read from Sablier's first frame of the case,
`grains_00000.vtu`), the same box, friction, gravity and tolerance, MigFlow's own stepping
(`time_integration.iterate`, its default queue solver, dt = 1 ms).

    python drop_block.py SABLIER_OUT_DIR RESULT_CSV [END_TIME]

Writes one CSV row: wall time (s), steps, grains lost (centre outside the box), grains
overlapping a wall by more than the tolerance, the largest overlap (m) at the end and
the tolerance; and the final centres and radii beside it (`.npz`).
"""

import re
import sys
import time

import numpy as np
from migflow import scontact, time_integration

DENSITY = 2500.0
FRICTION = 0.5
BOX = (0.0, 0.0, 0.4, 1.0)
DT = 1e-3


def read_frame(path):
    """Centres and radii of Sablier's grains frame (ASCII VTU)."""
    text = open(path).read()

    def array(name):
        m = re.search(rf'Name="{name}"[^>]*>([^<]*)<', text)
        return np.array(m.group(1).split(), float)

    points = array("Points").reshape(-1, 3)[:, :2]
    return points, array("radius")


def largest_overlap(x, r):
    """The largest overlap between two grains or a grain and a wall (m)."""
    worst = 0.0
    order = np.argsort(x[:, 0])
    xs, rs = x[order], r[order]
    reach = 2 * r.max()
    for a in range(len(xs)):
        b = a + 1
        while b < len(xs) and xs[b, 0] - xs[a, 0] < reach:
            d = np.linalg.norm(xs[b] - xs[a])
            worst = max(worst, rs[a] + rs[b] - d)
            b += 1
    x0, y0, x1, y1 = BOX
    walls = np.concatenate([x[:, 0] - x0, x[:, 1] - y0, x1 - x[:, 0], y1 - x[:, 1]])
    return max(worst, float(np.max(np.tile(r, 4) - walls)))


def main():
    out, csv = sys.argv[1], sys.argv[2]
    end_time = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
    x, r = read_frame(f"{out}/grains_00000.vtu")
    tolerance = 1e-4 * r.min()
    p = scontact.ParticleProblem(2)
    x0, y0, x1, y1 = BOX
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    for k, name in enumerate(["floor", "right", "lid", "left"]):
        a, b = np.array(corners[k]), np.array(corners[(k + 1) % 4])
        p.add_boundary_segment(a, b, name, material="wall")
    for xi, ri in zip(x, r):
        p.add_particle(xi, ri, np.pi * ri**2 * DENSITY, "glass")
    p.set_friction_coefficient(FRICTION, "glass", "glass")
    p.set_friction_coefficient(FRICTION, "glass", "wall")
    mass = np.pi * p.r()[:, 0] ** 2 * DENSITY
    gravity = np.array([0.0, -9.81]) * mass[:, None]
    steps, t = 0, 0.0
    start = time.perf_counter()
    while t < end_time - 0.5 * DT:
        time_integration.iterate(
            None, p, DT, external_particles_forces=gravity, contact_tol=tolerance
        )
        t += DT
        steps += 1
    wall = time.perf_counter() - start
    pos, rad = p.position(), p.r()[:, 0]
    np.savez(csv.rsplit(".", 1)[0] + ".npz", position=pos, radius=rad)
    centre_inside = (
        (pos[:, 0] >= x0) & (pos[:, 0] <= x1) & (pos[:, 1] >= y0) & (pos[:, 1] <= y1)
    )
    within = (
        (pos[:, 0] - rad >= x0 - tolerance)
        & (pos[:, 0] + rad <= x1 + tolerance)
        & (pos[:, 1] - rad >= y0 - tolerance)
        & (pos[:, 1] + rad <= y1 + tolerance)
    )
    lost = int(np.sum(~centre_inside))
    into_walls = int(np.sum(centre_inside & ~within))
    overlap = largest_overlap(pos[centre_inside], rad[centre_inside])
    with open(csv, "w") as f:
        f.write("code,grains,wall_time_s,simulated_time_s,steps,grains_lost,grains_into_walls,max_overlap_m,tolerance_m\n")
        f.write(f"migflow-1.4,{len(r)},{wall:.4g},{t:.6g},{steps},{lost},{into_walls},{overlap:.4g},{tolerance:.4g}\n")
    print(open(csv).read(), end="")


if __name__ == "__main__":
    main()

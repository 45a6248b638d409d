"""MigFlow 1.4's `2d_drag` (its shipped testcases/fluid_grains/drag/2d_drag.py) for
`benches/obstacle_channel.rs`, at its own size: the channel 0.3 x 1.4 m (y from -0.7 to
0.7), the disk R = 25 mm at the origin, r = 3 mm grains on its lattice, water, the stream
at 0.05 m/s, dt = 5e-3 with 10 contact sub-steps, contact tolerance 1e-3 r. Its
`2d_mesh.geo` is not shipped: the mesh is built here with the gmsh API, the edge length
0.02 m far from the disk and 0.0025 m on it (Sablier's `rectangle-with-hole` sizes).

    python obstacle_channel.py OUT_DIR RESULT_CSV SPIN_UP WINDOW [dry|immersed] [small]

Runs SPIN_UP simulated seconds, then times WINDOW more; `dry` runs the grains alone
(no fluid). `small` scales the channel to Sablier's `cases/obstacle_channel_small.toml`
(0.06 x 0.4 m, R = 1 cm, the mesh 0.01 m far and 0.002 m on the disk) and every zone
height with H / 1.4; the grains stay r = 3 mm. Writes one CSV row: code, grains, wall
time of the window (s), the window (s), steps in it, fluid mesh nodes, the mean drag over
it (N/m, contacts plus fluid), and OUT_DIR/series.csv: t, the grains, and the drag with
its contact and fluid parts (N/m), each averaged over 4 steps of the window.
"""

import os
import sys
import time

import gmsh
import numpy as np
from migflow import fluid, scontact, time_integration

W, H, R_IN, R = 0.3, 1.4, 0.025, 3e-3
FAR, NEAR = 0.02, 0.0025
if "small" in sys.argv[5:]:
    W, H, R_IN, FAR, NEAR = 0.06, 0.4, 0.01, 0.01, 0.002
# 2d_drag's zone heights (m) are for H = 1.4.
K = H / 1.4
V, RHOP, RHO, NU, MU_C = -0.05, 2500.0, 1000.0, 1e-6, 0.2
G = np.array([0.0, -9.81])
DT, SUB = 5e-3, 10


def mesh(path, far, near):
    """The channel less the disk, tagged as 2d_drag's .geo: Left, Right, Top, Bottom,
    Inner (the disk), Domain."""
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    occ = gmsh.model.occ
    box = occ.addRectangle(-W / 2, -H / 2, 0, W, H)
    disk = occ.addDisk(0, 0, 0, R_IN, R_IN)
    (surface,), _ = occ.cut([(2, box)], [(2, disk)])
    occ.synchronize()
    tags = {"Left": [], "Right": [], "Top": [], "Bottom": [], "Inner": []}
    for dim, c in gmsh.model.getBoundary([surface], oriented=False):
        x, y, _ = occ.getCenterOfMass(dim, abs(c))
        if abs(x) < 1e-9 and abs(y) < 1e-9:
            tags["Inner"].append(abs(c))
        elif abs(x + W / 2) < 1e-9:
            tags["Left"].append(abs(c))
        elif abs(x - W / 2) < 1e-9:
            tags["Right"].append(abs(c))
        elif y > 0:
            tags["Top"].append(abs(c))
        else:
            tags["Bottom"].append(abs(c))
    for name, curves in tags.items():
        gmsh.model.setPhysicalName(1, gmsh.model.addPhysicalGroup(1, curves), name)
    gmsh.model.setPhysicalName(2, gmsh.model.addPhysicalGroup(2, [surface[1]]), "Domain")
    field = gmsh.model.mesh.field
    dist = field.add("Distance")
    field.setNumbers(dist, "CurvesList", tags["Inner"])
    thr = field.add("Threshold")
    field.setNumber(thr, "InField", dist)
    field.setNumber(thr, "SizeMin", near)
    field.setNumber(thr, "SizeMax", far)
    field.setNumber(thr, "DistMin", 0.0)
    field.setNumber(thr, "DistMax", 0.15 * K)
    field.setAsBackgroundMesh(thr)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    gmsh.model.mesh.generate(2)
    nodes = len(gmsh.model.mesh.getNodes()[0])
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.write(path)
    gmsh.finalize()
    return nodes


def gen_rect(origin, w, h, step):
    """2d_drag's lattice."""
    eps = 1e-4 * step
    x = np.arange(-w / 2 + step - eps, w / 2 - step + eps, 2 * step) + origin[0]
    y = np.arange(step, h - step, 2 * step) + origin[1]
    x, y = np.meshgrid(x, y)
    return x.reshape(-1), y.reshape(-1)


def step(f, p, weight, after_sub_iter):
    """One step of `time_integration.iterate(f, p, DT, SUB, contact_tol=1e-3 R,
    external_particles_forces=weight, after_sub_iter=..., use_predictor_corrector=False)`.
    With a fluid, MigFlow 1.4's `iterate` does not pass `after_sub_iter` on to the grains'
    sub-steps (time_integration.py, its branch without predictor-corrector), so 2d_drag's
    contact drag reads 0 immersed; this is that branch with the callback passed. Like
    `iterate`, it hands the fluid the grains' unscaled volumes: the last `set_particles`
    before the fluid solve wins, so 2d_drag's `ratio_2d_3d` (0.7) does not reach it."""
    if f is None:
        time_integration.iterate(None, p, DT, SUB, contact_tol=1e-3 * R,
                                 external_particles_forces=weight,
                                 after_sub_iter=after_sub_iter)
        return
    f.set_particles(p.delassus(), p.volume(), p.position(), p.velocity(), p.omega(),
                    p.contact_forces())
    f.implicit_euler(DT, -1)
    forces = f.compute_node_force() + weight
    time_integration._advance_particles(p, forces, DT, SUB, 1e-3 * R,
                                        after_sub_iter=after_sub_iter)


def write_series(path, rows, every=4):
    """The window's steps averaged over `every` steps (0.02 s, Sablier's output interval
    in cases/obstacle_channel_small.toml), under Sablier's column names, so that
    `sablier stats --column channel.drag OUT_DIR` applies the same steady-window rule."""
    with open(path, "w") as series:
        series.write("t,grains,channel.drag,channel.contact_drag,channel.fluid_drag\n")
        for k in range(len(rows) // every):
            block = np.array(rows[k * every:(k + 1) * every])
            grains, contact, fluid_part = block[:, 1:].mean(axis=0)
            series.write(f"{block[-1, 0]},{grains},{contact + fluid_part},{contact},"
                         f"{fluid_part}\n")


def main():
    out, csv = sys.argv[1], sys.argv[2]
    spin_up, window = float(sys.argv[3]), float(sys.argv[4])
    dry = "dry" in sys.argv[5:]
    os.makedirs(out, exist_ok=True)
    msh = f"{out}/mesh.msh"
    nodes = mesh(msh, FAR, NEAR)
    p = scontact.ParticleProblem(2)
    p.load_msh_boundaries(msh, ["Inner", "Left", "Right"], material="Steel")
    p.set_friction_coefficient(MU_C, "Sand", "Sand")
    p.set_friction_coefficient(MU_C, "Sand", "Steel")
    x, y = gen_rect([0, -H / 2], W, 1.2 * K, R)
    for xi, yi in zip(x, y):
        if xi**2 + yi**2 > (R_IN + R) ** 2:
            p.add_particle((xi, yi), R, R**2 * np.pi * RHOP, "Sand")
    top = H / 2 - 0.2 * K
    x, y = gen_rect([0, top], W, 0.15 * K, 1.2 * R)
    for xi, yi in zip(x, y):
        p.add_particle((xi, yi), R, R**2 * np.pi * RHOP, "Sand")
    f = None
    if not dry:
        f = fluid.FluidProblem(2, G, NU * RHO, RHO)
        f.load_msh(msh)
        f.set_wall_boundary("Inner")
        for side in ["Left", "Right"]:
            f.set_wall_boundary(side, velocity=[0, V])
            f.set_strong_boundary(side, velocity=[0, V])
        f.set_open_boundary("Bottom", velocity=[0, V])
        f.set_strong_boundary("Bottom", velocity=[0, V])
        f.set_open_boundary("Top", pressure=0)
        inner = list(f.mesh_boundaries()).index(b"Inner")
    t, steps, drag, grains, rows = 0.0, 0, [], 0, []
    start = None
    while t < spin_up + window - 0.5 * DT:
        if start is None and t >= spin_up - 0.5 * DT:
            start, steps, grains = time.perf_counter(), 0, p.n_particles()
        y_body = p.body_position()[:, 1]
        keep = (y_body > -H / 2 + 0.15 * K) & (y_body < H / 2 - 4 * R)
        p.remove_bodies_flag(keep)
        nonzero = p.r()[:, 0] != 0
        position = p.position()[nonzero, :]
        held = p.body_position()[:, 1] < -H / 2 + 0.2 * K
        p.body_invert_mass()[held] = 0
        p.body_invert_inertia()[held] = 0
        n = position.shape[0]
        a = p.body_velocity()[p.n_bodies() - n :, :]
        b = p.body_omega()[p.n_bodies() - n :, :]
        c = p.body_invert_mass()[p.n_bodies() - n :, :]
        a[(c == 0)[:, 0], :] = [0, V]
        b[(c == 0)[:, 0], 0] = 0
        if np.amax(position[:, 1]) + R < top:
            for xi, yi in zip(x, y):
                p.add_particle((xi, yi), R, R**2 * np.pi * RHOP, "Sand")
        if f is not None:
            f.set_particles(p.delassus(), p.volume() * 0.7, p.position(), p.velocity(),
                            p.omega(), p.contact_forces())
        force = np.zeros(2)

        def accumulate(k):
            force[:] += np.sum(p.get_boundary_forces("Inner"), axis=0) / k

        mass = np.pi * p.r() ** 2 * RHOP
        step(f, p, G * mass, accumulate)
        contact = -force[1]
        if f is not None:
            # The disk's row, found by name: 2d_drag's `boundary_force()[0, :]` relies on
            # its .geo listing Inner first, and this mesh lists Left first.
            force += f.boundary_force()[inner, :]
        if start is not None:
            drag.append(-force[1])
            rows.append((t + DT, p.n_particles(), contact, -force[1] - contact))
        t += DT
        steps += 1
    wall = time.perf_counter() - start
    write_series(f"{out}/series.csv", rows)
    code = "migflow-1.4-dry" if dry else "migflow-1.4"
    with open(csv, "w") as out_csv:
        out_csv.write("code,grains,wall_time_s,window_s,steps,nodes,mean_drag\n")
        out_csv.write(f"{code},{grains},{wall},{window},{steps},{0 if dry else nodes},"
                      f"{np.mean(drag)}\n")


if __name__ == "__main__":
    main()

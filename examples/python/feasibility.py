#!/usr/bin/python3
"""Stiffness feasibility of the KUKA LWR 4 at two poses, with the stiffrt
Python module: the SFR (the exact region, eq. 3 march), the SFP (linearised
polytope) and the SFE (ellipsoid, eq. 5) of the translational displacements,
drawn in 3-D with matplotlib.

usage: PYTHONPATH=build/release/python examples/python/feasibility.py [OUT.png]
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

import stiffrt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
KC = np.diag([2500.0, 2500.0, 2500.0, 250.0, 250.0, 250.0])  # N/m, N m/rad
POSES_DEG = {
    "pose 1": [0.0, 30.0, 0.0, -60.0, 0.0, 45.0, 0.0],
    "pose 2": [20.0, 70.0, -10.0, -30.0, 30.0, 40.0, 0.0],
}
DIRECTION = [0.0, 0.0, -1.0]  # pushed down


def sfe_section(model, q):
    """The SFE of eq. (5), A = Kc J W^2 J^T Kc, cut by the plane of zero
    rotation: translational displacements dx with dx^T A_tt dx <= 1."""
    terms = stiffrt.model_terms(model, q)
    J = terms["jacobian"]
    W = np.diag(1.0 / model.torque_limits_Nm)
    A = KC @ J @ W @ W @ J.T @ KC
    return A[:3, :3]


def ellipsoid_mesh(A, count=24):
    vals, vecs = np.linalg.eigh(A)
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, count), np.linspace(0, np.pi, count // 2))
    sphere = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])
    pts = np.einsum("ij,jkl->ikl", vecs @ np.diag(1 / np.sqrt(vals)), sphere)
    return pts


def draw(ax, model, name, deg):
    q = np.radians(deg)
    r = stiffrt.region(model, q, KC, DIRECTION, directions=1000)
    x0 = np.array(r["x0_m"])
    mm = 1000.0
    sfr = (r["boundary"]["sfr_points_m"] - x0) * mm
    ax.scatter(sfr[:, 0], sfr[:, 1], sfr[:, 2], s=1.5, color="tab:blue", alpha=0.6, label="SFR (eq. 3 march)")
    verts = (r["boundary"]["sfp_vertices_m"] - x0) * mm
    polys = [verts[f] for f in r["boundary"]["sfp_faces"]]
    ax.add_collection3d(Poly3DCollection(polys, alpha=0.15, facecolor="tab:orange", edgecolor="tab:orange",
                                         linewidths=0.5))
    ax.plot([], [], color="tab:orange", label="SFP (linearised)")
    e = ellipsoid_mesh(sfe_section(model, q)) * mm
    ax.plot_wireframe(e[0], e[1], e[2], color="tab:green", linewidth=0.4, label="SFE (eq. 5)")
    ext = r["extent_m"]
    d = np.array(DIRECTION) * ext["sfr"] * mm
    ax.plot([0, d[0]], [0, d[1]], [0, d[2]], color="k", linewidth=1.5)
    lim = np.max(np.abs(np.vstack([sfr, verts]))) * 1.05
    ax.set_xlim(-lim, lim), ax.set_ylim(-lim, lim), ax.set_zlim(-lim, lim)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=18, azim=-60)
    ax.set_xlabel("dx [mm]"), ax.set_ylabel("dy [mm]"), ax.set_zlabel("dz [mm]")
    ax.set_title(f"{name}: q = {deg} deg\nalong -z: SFR {ext['sfr'] * mm:.1f} mm (joint {r['saturating_joint']}), "
                 f"SFP {ext['sfp'] * mm:.1f} mm, SFE {ext['sfe'] * mm:.1f} mm\n"
                 f"volumes: SFR {r['sfr']['volume_m3'] * 1e3:.2f} L, SFP {r['sfp']['volume_m3'] * 1e3:.2f} L "
                 f"(the SFR ends where the arm stretches out)",
                 fontsize=8)
    return r


def main():
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs" / "figures" / "python_feasibility_lwr4.png"
    model = stiffrt.load_model(str(ROOT / "config" / "robots" / "kuka_lwr4.yaml"))
    fig = plt.figure(figsize=(12, 6))
    for i, (name, deg) in enumerate(POSES_DEG.items()):
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        r = draw(ax, model, name, deg)
        print(f"{name}: SFR/SFP/SFE extent along -z = {r['extent_m']['sfr']:.4f} / {r['extent_m']['sfp']:.4f} / "
              f"{r['extent_m']['sfe']:.4f} m")
        if i == 0:
            ax.legend(loc="upper left", fontsize=7)
    fig.suptitle(f"{model.name}: stiffness feasibility of translational displacements, "
                 f"Kc = diag(2500 N/m, 250 N m/rad), stiffrt Python module", fontsize=10, y=0.99)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Plots of liner wear, from a run folder or a `millsim wear-cycle` folder.

    /usr/bin/python3 tools/plot_wear.py DIR [--out PNG_DIR]

A run folder (wear_map.csv): wear_shell.png, the worn depth over the mill angle of the shell;
wear_lifter.png, the worn depth round a lifter bar's section (trailing face from its foot, top,
leading face down to its foot), averaged over the bars and the mill length.
A wear-cycle folder (cycles.csv): the same for its first cycle, and wear_profiles.png (the
section of each bar at mid-length, cycle by cycle) and wear_power.png (net power, lifter height
and leading-face angle against liner life).
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def shell_radius(rows):
    """The shell's radius: the outermost centroid of the triangles that face the axis."""
    r = 0.0
    for t in rows:
        x, y = float(t["x_m"]), float(t["y_m"])
        rho = math.hypot(x, y)
        if rho > 0 and -(float(t["nx"]) * x + float(t["ny"]) * y) / rho > math.cos(math.radians(5)):
            r = max(r, rho)
    return r


def plot_shell(rows, png):
    """Depth (volume over area) of the shell triangles in 2-degree bins of the mill angle."""
    shell = [t for t in rows if int(t["lifter"]) < 0 and t["surface"] in ("shell", "liner")]
    if not shell:
        return
    edges = np.arange(0.0, 362.0, 2.0)
    vol, area = np.zeros(len(edges) - 1), np.zeros(len(edges) - 1)
    for t in shell:
        a = math.degrees(math.atan2(float(t["y_m"]), float(t["x_m"]))) % 360.0
        k = min(int(a / 2.0), len(vol) - 1)
        vol[k] += float(t["volume_m3"])
        area[k] += float(t["area_m2"])
    depth = np.divide(vol, area, out=np.zeros_like(vol), where=area > 0)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.step(edges[:-1], 1e9 * depth, where="post")
    ax.set_xlabel("mill angle from +x (deg, the lifters' frame)")
    ax.set_ylabel("worn depth (nm)")
    ax.set_title("Shell wear over the mill angle")
    ax.set_xlim(0, 360)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)


def plot_lifter(rows, png):
    """Depth round the section of the bars: s from the trailing foot over the top to the leading
    foot, in 0.5-mm bins, the triangles of every bar and the whole length together."""
    bars = [t for t in rows if int(t["lifter"]) >= 0]
    if not bars:
        return
    R = shell_radius(rows)
    centres = {}
    for t in bars:
        centres.setdefault(int(t["lifter"]), []).append(
            math.atan2(float(t["y_m"]), float(t["x_m"])))
    centre = {k: math.atan2(np.mean(np.sin(v)), np.mean(np.cos(v))) for k, v in centres.items()}
    pts = []
    for t in bars:
        c = centre[int(t["lifter"])]
        er, et = np.array([math.cos(c), math.sin(c)]), np.array([-math.sin(c), math.cos(c)])
        p = np.array([float(t["x_m"]), float(t["y_m"])])
        n = np.array([float(t["nx"]), float(t["ny"])])
        if abs(float(t["nz"])) > 0.5:
            continue  # end caps
        v, u = R - p @ er, p @ et  # in from the shell, along the turning direction
        pts.append((u, v, n @ et, n @ er, float(t["volume_m3"]), float(t["area_m2"])))
    pts = np.array(pts)
    h = pts[:, 1].max() + 1e-9  # the top's centroids are nearly at the bar's height
    w = pts[:, 0].max() - pts[:, 0].min()
    s = np.where(pts[:, 2] < -0.5, pts[:, 1],  # trailing face, up from the foot
                 np.where(pts[:, 2] > 0.5, h + w + (h - pts[:, 1]),  # leading face, down
                          h + (pts[:, 0] - pts[:, 0].min())))  # top, trailing to leading
    edges = np.arange(0.0, s.max() + 5e-4, 5e-4)
    vol, _ = np.histogram(s, edges, weights=pts[:, 4])
    area, _ = np.histogram(s, edges, weights=pts[:, 5])
    depth = np.divide(vol, area, out=np.zeros_like(vol), where=area > 0)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.step(1e3 * edges[:-1], 1e9 * depth, where="post")
    for x, label in ((h, "top"), (h + w, "leading face")):
        ax.axvline(1e3 * x, color="0.6", lw=0.8)
        ax.text(1e3 * x, ax.get_ylim()[1] * 0.95, " " + label, fontsize=8, va="top")
    ax.text(0, ax.get_ylim()[1] * 0.95, " trailing face", fontsize=8, va="top")
    ax.set_xlabel("position round the lifter's section (mm, from the trailing foot)")
    ax.set_ylabel("worn depth (nm)")
    ax.set_title("Lifter wear round the section (all bars, whole length)")
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)


def read_stl(path):
    """Triangles (n, 3, 3) of an ASCII STL."""
    v = []
    with open(path) as f:
        for line in f:
            p = line.split()
            if p and p[0] == "vertex":
                v.append([float(x) for x in p[1:4]])
    return np.array(v).reshape(-1, 3, 3)


def section(tris, z):
    """Segments where the triangles cross the plane z."""
    segs = []
    for t in tris:
        d = t[:, 2] - z
        pts = []
        for i in range(3):
            a, b = t[i], t[(i + 1) % 3]
            if (d[i] < 0) != (d[(i + 1) % 3] < 0):
                f = d[i] / (d[i] - d[(i + 1) % 3])
                pts.append(a + f * (b - a))
        if len(pts) == 2:
            segs.append(pts)
    return segs


def plot_cycles(folder, png_profiles, png_power):
    cycles = read_rows(os.path.join(folder, "cycles.csv"))
    profiles = read_rows(os.path.join(folder, "lifter_profiles.csv"))
    life = [float(r["life_h"]) for r in cycles]
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    axes[0].plot(life, [float(r["power_net_W"]) for r in cycles], "o-")
    axes[0].set_ylabel("net power (W)")
    bars = sorted({int(r["lifter"]) for r in profiles})
    for b in bars:
        rows = [r for r in profiles if int(r["lifter"]) == b]
        t = [float(r["life_h"]) for r in rows]
        axes[1].plot(t, [1e3 * float(r["height_m"]) for r in rows], "o-", label=f"lifter {b}")
        axes[2].plot(t, [float(r["leading_face_angle_deg"]) for r in rows], "o-")
    axes[1].set_ylabel("height (mm)")
    axes[1].legend(fontsize=8)
    axes[2].set_ylabel("leading face angle (deg)")
    axes[2].set_xlabel("liner life (h of operation)")
    axes[0].set_title("Net power and lifter profile over the liner's life")
    fig.tight_layout()
    fig.savefig(png_power, dpi=120)
    plt.close(fig)

    sections = bar_sections(folder, profiles)
    centres = sorted({c for _, c, _ in sections})
    n_cycles = 1 + max(k for k, _, _ in sections)
    fig, axes = plt.subplots(1, len(centres), figsize=(3 * len(centres), 3.4), squeeze=False)
    for k, c, seg in sections:
        i = centres.index(c)
        axes[0][i].plot(seg[0::2], seg[1::2], color=plt.cm.viridis(k / max(1, n_cycles - 1)), lw=1)
    for i, c in enumerate(centres):
        axes[0][i].set_title(f"bar at {c}°", fontsize=9)
        axes[0][i].set_aspect("equal")
        axes[0][i].set_xlabel("along the turning (mm)")
    axes[0][0].set_ylabel("in from the shell (mm)")
    fig.suptitle(f"Lifter sections at mid-length, cycles 0–{n_cycles - 1} (dark to light)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(png_profiles, dpi=120)
    plt.close(fig)


def bar_sections(folder, profiles):
    """(cycle, bar centre in degrees, [u0, v0, u1, v1] in mm) of each segment of the bars'
    sections at mid-length, in each bar's frame: from sections.csv, or cut from the cycles'
    liner.stl files and written there (the validation cache keeps the small file only)."""
    path = os.path.join(folder, "sections.csv")
    if os.path.exists(path):
        return [(int(r["cycle"]), int(r["bar_deg"]),
                 [float(r[k]) for k in ("u0_mm", "v0_mm", "u1_mm", "v1_mm")])
                for r in read_rows(path)]
    stls = sorted(d for d in os.listdir(folder) if d.startswith("cycle_")
                  and os.path.exists(os.path.join(folder, d, "liner.stl")))
    first = read_stl(os.path.join(folder, stls[0], "liner.stl"))
    z_mid = 0.5 * (first[:, :, 2].min() + first[:, :, 2].max())
    R = np.hypot(first[:, :, 0], first[:, :, 1]).max()
    centres = sorted({round(float(r["centre_angle_deg"])) for r in profiles if r["cycle"] == "0"})
    out = []
    for d in stls:
        k = int(d.split("_")[1])
        for s in section(read_stl(os.path.join(folder, d, "liner.stl")), z_mid):
            for c in centres:
                cr = math.radians(c)
                er = np.array([math.cos(cr), math.sin(cr)])
                et = np.array([-math.sin(cr), math.cos(cr)])
                uv = [(p[:2] @ et, R - p[:2] @ er) for p in s]
                # The bar and the shell beside it, not the far side of the mill.
                if max(abs(u) for u, _ in uv) < 0.02 and all(-0.003 < v < 0.05 for _, v in uv):
                    out.append((k, c, [1e3 * uv[0][0], 1e3 * uv[0][1], 1e3 * uv[1][0],
                                       1e3 * uv[1][1]]))
    with open(path, "w") as f:
        f.write("cycle,bar_deg,u0_mm,v0_mm,u1_mm,v1_mm\n")
        for k, c, seg in out:
            f.write(f"{k},{c}," + ",".join(f"{x:.6f}" for x in seg) + "\n")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder")
    ap.add_argument("--out", help="folder of the PNG files (default: the folder itself)")
    a = ap.parse_args()
    out = a.out or a.folder
    os.makedirs(out, exist_ok=True)
    run = a.folder
    if os.path.exists(os.path.join(a.folder, "cycles.csv")):
        plot_cycles(a.folder, os.path.join(out, "wear_profiles.png"),
                    os.path.join(out, "wear_power.png"))
        run = os.path.join(a.folder, "cycle_00")
    wear_map = os.path.join(run, "wear_map.csv")
    if not os.path.exists(wear_map):
        sys.exit(f"plot_wear.py: no {wear_map}")
    rows = read_rows(wear_map)
    plot_shell(rows, os.path.join(out, "wear_shell.png"))
    plot_lifter(rows, os.path.join(out, "wear_lifter.png"))
    print(f"plots in {out}")


if __name__ == "__main__":
    main()

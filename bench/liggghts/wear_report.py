#!/usr/bin/python3
"""Wear of the LIGGGHTS comparison (bench/liggghts/wear_compare.sh): millsim's wear map and LIGGGHTS'
Finnie wear, from the same exported state over the same steps, per surface and along lifters and shell.

LIGGGHTS (mill.in -var wear finnie) dumps, per mesh, the cumulative per-triangle "wear" of
mesh_module_stress.cpp: the sum over steps of 2 k E(gamma) |v_rel| |F| dt / area, a worn depth in
m, so the worn volume of a triangle is wear * area. Its triangles are matched to the export's STL
files (the same meshes, lab frame at the export angle) by the dump's meshid, which is the STL index;
millsim's wear_map.csv lists the same triangles by index within each surface, in the body frame.

Usage: wear_report.py EXPORT_DIR [--liggghts DIR] [--millsim DIR] [--json OUT.json] [--plots PREFIX]
  EXPORT_DIR   export.json and the STL files of millsim_export_liggghts export
  --liggghts   folder with LIGGGHTS' wear_<mesh>_<step>.vtk (default EXPORT_DIR/liggghts_wear_np1)
  --millsim    folder with millsim's wear_map.csv (default EXPORT_DIR/millsim_wear; absent: the
               LIGGGHTS side only), and its wear_series.csv and millsim_run_t*.json if written
  --from-step  subtract LIGGGHTS' wear at this step (a wear_series_* dump) to skip a start-up window
Needs numpy (and matplotlib for the plots): run with /usr/bin/python3.
"""
import argparse
import csv
import glob
import json
import math
import os
import re

import numpy as np

SURFACES = ("shell", "lifters", "end_walls")


# ---------------------------------------------------------------------------------------------
# Input files

def read_stl(path):
    """ASCII STL: facet normals (n, 3) and vertices (n, 3, 3)."""
    text = open(path).read()
    normals = np.array(re.findall(r"facet\s+normal\s+(\S+)\s+(\S+)\s+(\S+)", text), float)
    verts = np.array(re.findall(r"vertex\s+(\S+)\s+(\S+)\s+(\S+)", text), float).reshape(-1, 3, 3)
    if len(normals) != len(verts):
        raise SystemExit(f"wear_report.py: {path}: {len(normals)} normals for {len(verts)} facets")
    return normals, verts


def read_mesh_vtk(path):
    """Legacy ASCII VTK polydata written by LIGGGHTS' dump mesh/vtk: triangle vertices (n, 3, 3)
    and the cell-data arrays (meshid, wear, area) by name."""
    tok = open(path).read().split()
    i = tok.index("POINTS")
    npts = int(tok[i + 1])
    points = np.array(tok[i + 3:i + 3 + 3 * npts], float).reshape(-1, 3, 3)
    i = tok.index("CELL_DATA")
    ncell = int(tok[i + 1])
    arrays = {}
    if tok[i + 2] == "FIELD":
        narr, i = int(tok[i + 4]), i + 5
        for _ in range(narr):
            name, ncomp, ntup = tok[i], int(tok[i + 1]), int(tok[i + 2])
            arrays[name] = np.array(tok[i + 4:i + 4 + ncomp * ntup], float)
            i += 4 + ncomp * ntup
    if len(points) != ncell:
        raise SystemExit(f"wear_report.py: {path}: {len(points)} triangles, {ncell} cells")
    return points, arrays


def rot_z(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def dump_files(folder, prefix):
    """{step: path} of folder/prefix_<step>.vtk."""
    out = {}
    for p in glob.glob(os.path.join(folder, f"{prefix}_*.vtk")):
        m = re.fullmatch(re.escape(prefix) + r"_(\d+)\.vtk", os.path.basename(p))
        if m:
            out[int(m.group(1))] = p
    return out


def liggghts_surface(lig_dir, export_dir, info, mesh, from_step, checks):
    """LIGGGHTS' wear of one mesh in STL order: depth (m), area, volume, with the STL geometry."""
    files = dump_files(lig_dir, f"wear_{mesh}")
    if not files:
        return None
    step = max(files)
    points, arr = read_mesh_vtk(files[step])
    n = len(points)
    ids = arr["meshid"].astype(int)
    if not np.array_equal(np.sort(ids), np.arange(n)):
        raise SystemExit(f"wear_report.py: {files[step]}: meshid is not a permutation of 0..{n - 1}")
    order = np.argsort(ids)
    wear, area, points = arr["wear"][order], arr["area"][order], points[order]
    if from_step:
        series = dump_files(lig_dir, f"wear_series_{mesh}")
        series.update(dump_files(lig_dir, f"wear_{mesh}"))
        if from_step not in series:
            raise SystemExit(f"wear_report.py: no {mesh} wear dump at step {from_step} in {lig_dir}")
        _, a0 = read_mesh_vtk(series[from_step])
        wear = wear - a0["wear"][np.argsort(a0["meshid"].astype(int))]

    # The STL file this mesh was read from (the end walls: fans or millsim's ring mesh).
    names = [mesh] if mesh != "end_walls" else ["end_walls_fan", "end_walls"]
    stl = None
    for name in names:
        path = os.path.join(export_dir, name + ".stl")
        if os.path.exists(path):
            normals, verts = read_stl(path)
            if len(verts) == n:
                stl = name
                break
    if stl is None:
        raise SystemExit(f"wear_report.py: no STL in {export_dir} with the {n} triangles of {mesh}")
    # meshid = STL index: the dumped triangles are the STL's, turned by omega t (float output).
    moved = verts @ rot_z(info["omega_rad_s"] * step * info["dt_s"]).T
    checks[f"liggghts_{mesh}_vs_stl_max_vertex_dev_m"] = float(np.abs(moved - points).max())
    stl_area = 0.5 * np.linalg.norm(np.cross(verts[:, 1] - verts[:, 0], verts[:, 2] - verts[:, 0]), axis=1)
    checks[f"liggghts_{mesh}_area_max_rel_dev"] = float(np.max(np.abs(area / stl_area - 1.0)))
    to_body = rot_z(-info["export_angle_rad"])
    vb = verts @ to_body.T
    return {"stl": stl, "step": step, "from_step": from_step, "depth_m": wear, "area_m2": area,
            "volume_m3": wear * area, "centroid_m": vb.mean(axis=1), "normal": normals @ to_body.T,
            "verts_body_m": vb, "negative": int(np.sum(wear < 0.0)), "nan": int(np.sum(~np.isfinite(wear)))}


def millsim_surfaces(path):
    """millsim's wear_map.csv by surface, rows ordered by triangle index."""
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.setdefault(r["surface"], []).append(r)
    out = {}
    for name, rs in rows.items():
        rs.sort(key=lambda r: int(r["triangle"]))
        col = lambda k: np.array([float(r[k]) for r in rs])
        tri = np.array([int(r["triangle"]) for r in rs])
        if not np.array_equal(tri, np.arange(len(rs))):
            raise SystemExit(f"wear_report.py: {path}: {name} triangles are not 0..{len(rs) - 1}")
        out[name] = {"lifter": np.array([int(r["lifter"]) for r in rs]),
                     "centroid_m": np.stack([col("x_m"), col("y_m"), col("z_m")], axis=1),
                     "normal": np.stack([col("nx"), col("ny"), col("nz")], axis=1),
                     "area_m2": col("area_m2"), "volume_m3": col("volume_m3"), "depth_m": col("depth_m")}
    return out


def millsim_series(path):
    """{step: {surface: cumulative volume}} of millsim's wear_series.csv (whole surfaces only)."""
    out = {}
    if os.path.exists(path):
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                if r["lifter"] == "-1":
                    out.setdefault(int(r["step"]), {})[r["surface"]] = float(r["volume_m3"])
    return out


def interval_statistics(lig_series, ms_series, last_step, lig, ms):
    """Statistical error of each code's total from the scatter of its wear over the intervals
    between the series dumps (taken as independent): sigma_total = sqrt(n) sd(increments); and of
    the ratio from the paired differences of the two codes' increments over the same intervals."""
    out = {}
    for s in SURFACES:
        cum = {}
        for code, series, final in (("liggghts", lig_series, lig.get(s)), ("millsim", ms_series, ms.get(s))):
            if final is None:
                continue
            c = {0: 0.0}
            c.update({st: v[s] for st, v in series.items() if s in v and 0 < st < last_step})
            c[last_step] = float(final["volume_m3"].sum())
            cum[code] = c
        row = {}
        for code, c in cum.items():
            st = sorted(c)
            d = np.diff([c[k] for k in st])
            if len(d) >= 3:
                row[code] = {"intervals": len(d), "sd_increment_m3": float(np.std(d, ddof=1)),
                             "rel_error_total": float(np.sqrt(len(d)) * np.std(d, ddof=1) / d.sum())}
        if len(cum) == 2:
            st = sorted(set(cum["liggghts"]) & set(cum["millsim"]))
            dl = np.diff([cum["liggghts"][k] for k in st])
            dm = np.diff([cum["millsim"][k] for k in st])
            if len(st) - 1 >= 3:
                r = dm.sum() / dl.sum()
                row["ratio"] = float(r)
                row["ratio_sigma"] = float(np.sqrt(len(dl)) * np.std(dm - r * dl, ddof=1) / dl.sum())
                row["increment_correlation"] = float(np.corrcoef(dl, dm)[0, 1])
        if row:
            out[s] = row
    return out


# ---------------------------------------------------------------------------------------------
# Geometry in the body frame

def mean_angle_deg(points):
    """Angle about the axis, counter-clockwise from +x in [0, 360), of the points' mean."""
    x, y = points[:, :2].mean(axis=0)
    return math.degrees(math.atan2(y, x)) % 360.0


def lifter_components(verts_body):
    """Lifter bar of each triangle: connected components of triangles sharing a vertex, numbered
    by the angle of the bar (counter-clockwise from +x, as millsim numbers them from first_angle)."""
    n = len(verts_body)
    parent = list(range(n))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a
    owner = {}
    for t in range(n):
        for v in verts_body[t]:
            key = tuple(np.round(v, 9))
            if key in owner:
                parent[find(t)] = find(owner[key])
            else:
                owner[key] = t
    roots = np.array([find(t) for t in range(n)])
    comps = sorted(set(roots), key=lambda r: mean_angle_deg(verts_body[roots == r].reshape(-1, 3)))
    label = np.empty(n, int)
    for k, r in enumerate(comps):
        label[roots == r] = k
    return label


def lifter_faces(centroid, normal):
    """leading | trailing | top | cap | other, from the normal (into the mill) at the centroid:
    the mill turns counter-clockwise about +z, so the leading face's normal points along +theta."""
    r = np.hypot(centroid[:, 0], centroid[:, 1])
    rhat = np.stack([centroid[:, 0] / r, centroid[:, 1] / r, np.zeros_like(r)], axis=1)
    that = np.stack([-rhat[:, 1], rhat[:, 0], np.zeros_like(r)], axis=1)
    nt, nr, nz = (normal * that).sum(1), (normal * rhat).sum(1), normal[:, 2]
    face = np.full(len(r), "other", dtype=object)
    face[nt > 0.7] = "leading"
    face[nt < -0.7] = "trailing"
    face[nr < -0.7] = "top"
    face[np.abs(nz) > 0.7] = "cap"
    return face


def binned_depth(x, area, volume, edges, group=None):
    """Mean worn depth (sum of volumes / sum of areas) of the triangles in each bin of x, and with
    group (e.g. the lifter of each triangle) the same per group."""
    idx = np.digitize(x, edges) - 1
    out = []
    for b in range(len(edges) - 1):
        sel = idx == b
        if sel.any():
            row = {"lo": float(edges[b]), "hi": float(edges[b + 1]), "x_mean": float(np.mean(x[sel])),
                   "triangles": int(sel.sum()), "area_m2": float(area[sel].sum()),
                   "volume_m3": float(volume[sel].sum()), "depth_m": float(volume[sel].sum() / area[sel].sum())}
            if group is not None:
                row["depth_by_group_m"] = {}
                for g in np.unique(group[sel]):
                    in_g = sel & (group == g)
                    row["depth_by_group_m"][int(g)] = float(volume[in_g].sum() / area[in_g].sum())
            out.append(row)
    return out


def shell_angle_deg(centroid):
    return np.degrees(np.arctan2(centroid[:, 1], centroid[:, 0])) % 360.0


# ---------------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("export_dir")
    ap.add_argument("--liggghts", help="LIGGGHTS run folder (default EXPORT_DIR/liggghts_wear_np1)")
    ap.add_argument("--millsim", help="millsim run folder with wear_map.csv (default EXPORT_DIR/millsim_wear)")
    ap.add_argument("--from-step", type=int, default=0, help="LIGGGHTS: count wear from this step on")
    ap.add_argument("--height-bins", type=int, default=6, help="bins over the lifter height (default 6)")
    ap.add_argument("--shell-bin-deg", type=float, default=2.0, help="shell angle bin width (default 2)")
    ap.add_argument("--json", help="write the results here")
    ap.add_argument("--plots", help="PNG prefix: PREFIX_lifter_profile.png, PREFIX_shell_angle.png")
    a = ap.parse_args()
    d = a.export_dir
    info = json.load(open(os.path.join(d, "export.json")))
    lig_dir = a.liggghts or os.path.join(d, "liggghts_wear_np1")
    ms_dir = a.millsim or os.path.join(d, "millsim_wear")
    ms_file = os.path.join(ms_dir, "wear_map.csv")

    checks = {}
    lig = {}
    for s in SURFACES:
        r = liggghts_surface(lig_dir, d, info, s, a.from_step, checks)
        if r is not None:
            lig[s] = r
    if not lig:
        raise SystemExit(f"wear_report.py: no wear_<mesh>_<step>.vtk in {lig_dir} (mill.in -var wear finnie)")
    steps = {r["step"] for r in lig.values()}
    if len(steps) != 1:
        raise SystemExit(f"wear_report.py: the meshes' last wear dumps are at different steps {sorted(steps)}")
    step = steps.pop()
    ms = millsim_surfaces(ms_file) if os.path.exists(ms_file) else {}
    if not ms:
        print(f"No millsim wear map ({ms_file}): LIGGGHTS only", flush=True)

    _, shell_verts = read_stl(os.path.join(d, "shell.stl"))
    R = float(np.median(np.hypot(shell_verts[..., 0], shell_verts[..., 1])))
    window_s = (step - a.from_step) * info["dt_s"]
    res = {"export_dir": os.path.abspath(d), "liggghts_dir": os.path.abspath(lig_dir),
           "millsim_file": os.path.abspath(ms_file) if ms else None,
           "liggghts_steps": [a.from_step, step], "window_s": window_s,
           "revolutions": window_s * info["omega_rad_s"] / (2 * math.pi), "shell_radius_m": R,
           "liggghts_meshes": {s: lig[s]["stl"] for s in lig}, "checks": checks, "totals_m3": {},
           "ratio_millsim_over_liggghts": {}}

    # LIGGGHTS' totals at its series dumps (-var wear_dump_steps): how steadily the wear grows.
    series = {}
    for s in SURFACES:
        files = dump_files(lig_dir, f"wear_series_{s}")
        for st in sorted(files):
            _, arr = read_mesh_vtk(files[st])
            series.setdefault(st, {})[s] = float((arr["wear"] * arr["area"]).sum())
    res["liggghts_series_m3"] = [dict(step=st, **v) for st, v in sorted(series.items())]
    ms_series = millsim_series(os.path.join(ms_dir, "wear_series.csv")) if ms else {}
    res["millsim_series_m3"] = [dict(step=st, **v) for st, v in sorted(ms_series.items())]
    # Intervals from step 0 on only: with --from-step the totals start elsewhere.
    res["statistics"] = interval_statistics(series, ms_series, step, lig, ms) if not a.from_step else {}
    for p in sorted(glob.glob(os.path.join(ms_dir, "millsim_run_t*.json"))) if ms else []:
        run = json.load(open(p))
        if "wear_on_edges_m3" in run:
            res["millsim_edges"] = {k: run[k] for k in ("wear_on_edges_m3", "wear_on_corners_m3",
                                                        "wear_moved_to_liggghts_owner_m3")}

    # Index matching: LIGGGHTS' STL triangles turned back to the body frame against millsim's.
    for s in SURFACES:
        if s in lig and s in ms:
            if len(ms[s]["area_m2"]) != len(lig[s]["area_m2"]):
                checks[f"{s}_index_match"] = (f"not matched: millsim {len(ms[s]['area_m2'])} triangles, "
                                              f"LIGGGHTS ({lig[s]['stl']}) {len(lig[s]['area_m2'])}")
                continue
            m, g = ms[s], lig[s]
            checks[f"{s}_centroid_max_dev_m"] = float(np.linalg.norm(m["centroid_m"] - g["centroid_m"], axis=1).max())
            checks[f"{s}_normal_min_dot"] = float((m["normal"] * g["normal"]).sum(1).min())
            checks[f"{s}_area_max_rel_dev"] = float(np.max(np.abs(m["area_m2"] / g["area_m2"] - 1.0)))

    # Totals per surface.
    for s in SURFACES:
        row = {}
        if s in lig:
            row["liggghts"] = float(lig[s]["volume_m3"].sum())
            row["liggghts_mean_depth_m"] = float(lig[s]["volume_m3"].sum() / lig[s]["area_m2"].sum())
            row["liggghts_max_depth_m"] = float(lig[s]["depth_m"].max())
            row["liggghts_negative_triangles"] = lig[s]["negative"]
            row["liggghts_nan_triangles"] = lig[s]["nan"]
        if s in ms:
            row["millsim"] = float(ms[s]["volume_m3"].sum())
            row["millsim_mean_depth_m"] = float(ms[s]["volume_m3"].sum() / ms[s]["area_m2"].sum())
            row["millsim_max_depth_m"] = float(ms[s]["depth_m"].max())
        res["totals_m3"][s] = row
        if "liggghts" in row and "millsim" in row and row["liggghts"] != 0.0:
            res["ratio_millsim_over_liggghts"][s] = row["millsim"] / row["liggghts"]

    # Lifters: faces, leading-face profile over the height above the shell.
    codes = {}
    if "lifters" in lig:
        lt = lig["lifters"]
        codes["liggghts"] = dict(lt, lifter=lifter_components(lt["verts_body_m"]))
        h = float(  # lifter height: the top's vertices
            R - np.hypot(lt["verts_body_m"][..., 0], lt["verts_body_m"][..., 1]).min())
    if "lifters" in ms and "lifters" in lig:
        codes["millsim"] = ms["lifters"]
    if "millsim" in codes and len(codes["millsim"]["lifter"]) == len(codes["liggghts"]["lifter"]):
        checks["lifter_numbering_agrees"] = bool(np.array_equal(codes["millsim"]["lifter"],
                                                                codes["liggghts"]["lifter"]))
    res["lifters"] = {}
    edges = np.linspace(0.0, h, a.height_bins + 1) if codes else None
    for code, c in codes.items():
        face = lifter_faces(c["centroid_m"], c["normal"])
        height = R - np.hypot(c["centroid_m"][:, 0], c["centroid_m"][:, 1])
        total = float(c["volume_m3"].sum())
        by_face = {f: float(c["volume_m3"][face == f].sum())
                   for f in ("leading", "top", "trailing", "cap", "other")}
        lead = face == "leading"
        per_lifter = {int(k): float(c["volume_m3"][c["lifter"] == k].sum()) for k in np.unique(c["lifter"])}
        angles = [mean_angle_deg(c["centroid_m"][c["lifter"] == k]) for k in np.unique(c["lifter"])]
        res["lifters"][code] = {
            "angle_deg": angles,
            "volume_by_face_m3": by_face,
            "fraction_by_face": {f: (v / total if total else float("nan")) for f, v in by_face.items()},
            "volume_by_lifter_m3": per_lifter,
            "leading_face_triangles": int(lead.sum()),
            "leading_profile": binned_depth(height[lead], c["area_m2"][lead], c["volume_m3"][lead], edges,
                                            c["lifter"][lead])}

    # Shell: worn depth over the angle in the mill frame, and folded over the lifter spacing.
    n_lifters = int(codes["liggghts"]["lifter"].max() + 1) if "liggghts" in codes else (
        int(ms["lifters"]["lifter"].max() + 1) if "lifters" in ms else 1)
    sector = 360.0 / max(n_lifters, 1)
    res["shell"] = {"bin_deg": a.shell_bin_deg, "sector_deg": sector}
    for code, c in (("liggghts", lig.get("shell")), ("millsim", ms.get("shell"))):
        if c is None:
            continue
        th = shell_angle_deg(c["centroid_m"])
        bins = lambda span: np.arange(0.0, span + 1e-9, a.shell_bin_deg)
        full = binned_depth(th, c["area_m2"], c["volume_m3"], bins(360.0))
        fold = binned_depth(th % sector, c["area_m2"], c["volume_m3"], bins(sector))
        res["shell"][code] = {"by_angle": full, "folded": fold}

    print_report(res, info)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=2)
    if a.plots:
        plot(res, a.plots, h if codes else None)


def print_report(res, info):
    print(f"Wear window: LIGGGHTS steps {res['liggghts_steps'][0]}..{res['liggghts_steps'][1]} = "
          f"{res['window_s']:.4f} s = {res['revolutions']:.3f} revolution(s) at {info['speed_rpm']:.2f} rpm; "
          f"LIGGGHTS meshes {res['liggghts_meshes']}")
    print("Checks:")
    for k, v in res["checks"].items():
        print(f"  {k}: {v}")
    nan = float("nan")
    print("Worn volume (m^3)   LIGGGHTS     millsim      millsim/LIGGGHTS  mean depth (m): LIGGGHTS, millsim")
    for s, row in res["totals_m3"].items():
        ratio = res["ratio_millsim_over_liggghts"].get(s, nan)
        print(f"  {s:16s} {row.get('liggghts', nan):12.5e} {row.get('millsim', nan):12.5e} {ratio:10.4f}"
              f"        {row.get('liggghts_mean_depth_m', nan):.4e}, {row.get('millsim_mean_depth_m', nan):.4e}")
        if row.get("liggghts_negative_triangles") or row.get("liggghts_nan_triangles"):
            print(f"    LIGGGHTS: {row['liggghts_negative_triangles']} negative, "
                  f"{row['liggghts_nan_triangles']} non-finite triangles")
    if res["liggghts_series_m3"]:
        print("LIGGGHTS worn volume since step 0 at its series dumps (m^3):")
        for row in res["liggghts_series_m3"]:
            print(f"  step {row['step']:8d}: " + ", ".join(f"{s} {row[s]:.4e}" for s in SURFACES if s in row))
    if res["statistics"]:
        print("Statistical error of the totals, from the wear over the intervals between series dumps:")
        for s, row in res["statistics"].items():
            parts = [f"{c} +-{100 * row[c]['rel_error_total']:.1f} % ({row[c]['intervals']} intervals)"
                     for c in ("liggghts", "millsim") if c in row]
            if "ratio" in row:
                parts.append(f"ratio {row['ratio']:.3f} +- {row['ratio_sigma']:.3f} (paired, increments "
                             f"correlated {row['increment_correlation']:.2f})")
            print(f"  {s:10s} " + "; ".join(parts))
    if "millsim_edges" in res:
        e = res["millsim_edges"]
        print(f"millsim: {e['wear_on_edges_m3']:.4e} m^3 worn at shared edges, {e['wear_on_corners_m3']:.4e} at "
              f"corners, {e['wear_moved_to_liggghts_owner_m3']:.4e} of it booked on LIGGGHTS' owner triangle")
    for code, L in res["lifters"].items():
        fr = ", ".join(f"{f} {100 * v:.1f} %" for f, v in L["fraction_by_face"].items() if v == v and v > 0)
        print(f"Lifters, {code}: by face {fr}; by lifter "
              + ", ".join(f"{v:.3e}" for v in L["volume_by_lifter_m3"].values()) + " m^3")
        print(f"  leading face ({L['leading_face_triangles']} triangles), mean worn depth by height above the shell:")
        for b in L["leading_profile"]:
            print(f"    {1e3 * b['lo']:5.2f}-{1e3 * b['hi']:5.2f} mm (centroids at {1e3 * b['x_mean']:5.2f} mm, "
                  f"{b['triangles']:2d} tri): {b['depth_m']:.4e} m (by lifter "
                  + ", ".join(f"{v:.3e}" for v in b["depth_by_group_m"].values()) + ")")
    for code in ("liggghts", "millsim"):
        if code in res["shell"]:
            fold = res["shell"][code]["folded"]
            deep = max(fold, key=lambda b: b["depth_m"])
            print(f"Shell, {code}: folded over {res['shell']['sector_deg']:.0f} deg, depth "
                  f"{min(b['depth_m'] for b in fold):.3e} .. {deep['depth_m']:.3e} m "
                  f"(deepest at {deep['lo']:.0f}-{deep['hi']:.0f} deg after a lifter)")


def plot(res, prefix, h):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    style = {"liggghts": dict(color="tab:blue", marker="o", label="LIGGGHTS 3.8"),
             "millsim": dict(color="tab:red", marker="s", label="millsim")}
    if res["lifters"]:
        fig, ax = plt.subplots(figsize=(5.5, 4.5))
        for code, L in res["lifters"].items():
            p = L["leading_profile"]
            ax.plot([1e9 * b["depth_m"] for b in p], [1e3 * b["x_mean"] for b in p], **style[code])
        ax.set_xlim(left=0.0)
        ax.set_xlabel("mean worn depth (nm)")
        ax.set_ylabel("height above the shell of the triangle centroids (mm)")
        ax.axhline(1e3 * h, color="grey", ls="--", lw=1, label="lifter top")
        fig.text(0.01, 0.01, "Each point: the leading-face triangles whose centroid lies in a height bin; "
                 "with 2 triangles\nper face, each spanning the whole height, there are two points.", fontsize=7)
        ax.set_ylim(0.0, 1.1e3 * h)
        ax.set_title(f"Lifter leading faces, {res['revolutions']:.3g} revolution(s)")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right")
        fig.tight_layout(rect=(0.0, 0.05, 1.0, 1.0))
        fig.savefig(prefix + "_lifter_profile.png", dpi=120)
        plt.close(fig)
    codes = [c for c in ("liggghts", "millsim") if c in res["shell"]]
    if codes:
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7))
        for code in codes:
            st = dict(style[code], marker=None)
            for ax, key in ((a1, "by_angle"), (a2, "folded")):
                b = res["shell"][code][key]
                depth_nm = [1e9 * x["depth_m"] for x in b]
                ax.step([x["lo"] for x in b] + [b[-1]["hi"]], depth_nm + depth_nm[-1:], where="post", **st)
        for code, L in res["lifters"].items():
            for ang in L["angle_deg"]:
                a1.axvline(ang, color="grey", ls=":", lw=1)
            break
        a1.set_xlabel("shell angle in the mill frame (deg; dotted: lifters)")
        a1.set_xlim(0.0, 360.0)
        a2.set_xlim(0.0, res["shell"]["sector_deg"])
        a2.set_xlabel(f"shell angle modulo the lifter spacing ({res['shell']['sector_deg']:.0f} deg)")
        for ax in (a1, a2):
            ax.set_ylabel("worn depth (nm)")
            ax.grid(alpha=0.3)
            ax.legend()
        a1.set_title(f"Shell, {res['revolutions']:.3g} revolution(s), {res['shell']['bin_deg']:g} deg bins")
        fig.tight_layout()
        fig.savefig(prefix + "_shell_angle.png", dpi=120)
        plt.close(fig)


if __name__ == "__main__":
    main()

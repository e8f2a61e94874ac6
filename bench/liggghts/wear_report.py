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
  --plots      PREFIX_lifter_profile.png (the leading faces' mean depth over the height above the
               shell), PREFIX_lifter_section.png (round the bars' section: trailing face up, top,
               leading face down), PREFIX_shell_angle.png (over the shell's angle, and folded over
               the lifter spacing), each code's points and the ratio millsim / LIGGGHTS
Profiles: one bin per strip of the mesh (the distinct vertex positions along the profile; see
mill.lifters.facet_size_m: an undivided face is a single bin), positions in each bar's frame (height
= distance in from the shell along the bar's centre line). Error bars: the standard error of the
mean over the bars (shell: over the sectors between them); with series dumps, LIGGGHTS' error from
its intervals is in the JSON as well (depth_sigma_series_m; millsim's series has totals only).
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


def ball_diameters(path):
    """Diameters (m) of the balls in a read_data file of atom_style granular (id type d rho x y z)."""
    lines = open(path).read().splitlines()
    i = next(k for k, line in enumerate(lines) if line.strip() == "Atoms")
    d = []
    for line in lines[i + 1:]:
        f = line.split()
        if not f:
            if d:
                break
            continue
        if not f[0].lstrip("-").isdigit():
            break
        d.append(float(f[2]))
    return np.array(d)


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


def binned_depth(x, area, volume, edges, group=None, series=None):
    """Mean worn depth (sum of volumes / sum of areas) of the triangles in each bin of x. With group
    (the lifter bar or shell sector of each triangle) the same per group, and the standard error of
    the bin's depth from the scatter of the groups' depths (sd / sqrt(groups)). With series (the
    cumulative volume of every triangle at the series dumps, [(step, volumes)] from step 0 to the
    last) the error of the bin's depth from the scatter of its increments between the dumps,
    sqrt(intervals) sd(increments) / area, as interval_statistics does for the totals."""
    idx = np.digitize(x, edges) - 1
    out = []
    for b in range(len(edges) - 1):
        sel = idx == b
        if sel.any():
            a = area[sel].sum()
            row = {"lo": float(edges[b]), "hi": float(edges[b + 1]), "x_mean": float(np.mean(x[sel])),
                   "triangles": int(sel.sum()), "area_m2": float(a),
                   "volume_m3": float(volume[sel].sum()), "depth_m": float(volume[sel].sum() / a)}
            if group is not None:
                row["depth_by_group_m"] = {}
                for g in np.unique(group[sel]):
                    in_g = sel & (group == g)
                    row["depth_by_group_m"][int(g)] = float(volume[in_g].sum() / area[in_g].sum())
                d = list(row["depth_by_group_m"].values())
                if len(d) >= 2:
                    row["depth_sem_groups_m"] = float(np.std(d, ddof=1) / math.sqrt(len(d)))
            if series is not None and len(series) >= 4:
                inc = np.diff([v[sel].sum() for _, v in series])
                row["depth_sigma_series_m"] = float(math.sqrt(len(inc)) * np.std(inc, ddof=1) / a)
            out.append(row)
    return out


def strip_edges(values, tol=1e-6):
    """The distinct values (m) of the vertices' coordinate along a profile: the strip boundaries,
    merged where closer than tol (float noise of the STL's 9 digits)."""
    v = np.sort(np.asarray(values, float).ravel())
    keep = [v[0]]
    for x in v[1:]:
        if x - keep[-1] > tol:
            keep.append(x)
    return np.array(keep)


def bar_frame(points, lifter, centres_rad, R):
    """(u, v) of points (n, 3) or (n, k, 3) on the lifter bars numbered lifter (n): u along the
    turning from the bar's centre line, v in from the shell along the bar's centre line (the
    frame of build_fine_bar: point = (R - v) e_r + u e_t + z e_z)."""
    c = np.array([centres_rad[int(k)] for k in lifter])
    er = np.stack([np.cos(c), np.sin(c)], axis=-1)
    et = np.stack([-np.sin(c), np.cos(c)], axis=-1)
    if points.ndim == 3:
        er, et = er[:, None, :], et[:, None, :]
    return (points[..., :2] * et).sum(-1), R - (points[..., :2] * er).sum(-1)


def section_corners(u, v, face):
    """The corners of the bars' section from the vertices' (u, v) (n, 3) of their faces: base and
    top of the trailing face, top and base of the leading face; and the faces' lengths."""
    def ends(f):
        uu, vv = u[face == f].ravel(), v[face == f].ravel()
        lo, hi = np.argmin(vv), np.argmax(vv)
        return np.array([uu[lo], vv[lo]]), np.array([uu[hi], vv[hi]])
    bl, tl = ends("trailing")
    br, tr = ends("leading")
    c = {"trailing_base": bl, "trailing_top": tl, "leading_top": tr, "leading_base": br}
    lengths = {"trailing": float(np.linalg.norm(tl - bl)), "top": float(np.linalg.norm(tr - tl)),
               "leading": float(np.linalg.norm(br - tr))}
    return c, lengths


def section_position(u, v, face, corners, lengths):
    """Position round the section (m): up the trailing face from its base, over the top, down the
    leading face to its base; NaN on the end caps."""
    p = np.stack([u, v], axis=-1)
    face = np.broadcast_to(face if np.ndim(u) == 1 else face[:, None], np.shape(u))
    dist = lambda c: np.linalg.norm(p - corners[c], axis=-1)
    return np.where(face == "trailing", dist("trailing_base"),
                    np.where(face == "top", lengths["trailing"] + dist("trailing_top"),
                             np.where(face == "leading", lengths["trailing"] + lengths["top"]
                                      + dist("leading_top"), np.nan)))


def shell_angle_deg(centroid):
    return np.degrees(np.arctan2(centroid[:, 1], centroid[:, 0])) % 360.0


# ---------------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("export_dir")
    ap.add_argument("--liggghts", help="LIGGGHTS run folder (default EXPORT_DIR/liggghts_wear_np1)")
    ap.add_argument("--millsim", help="millsim run folder with wear_map.csv (default EXPORT_DIR/millsim_wear)")
    ap.add_argument("--from-step", type=int, default=0, help="LIGGGHTS: count wear from this step on")
    ap.add_argument("--height-bins", type=int, default=0,
                    help="equal bins over the lifter height (default 0: one bin per strip of the mesh)")
    ap.add_argument("--shell-bin-deg", type=float, default=2.0, help="shell angle bin width (default 2)")
    ap.add_argument("--json", help="write the results here")
    ap.add_argument("--plots", help="PNG prefix: PREFIX_lifter_profile.png, PREFIX_lifter_section.png, "
                    "PREFIX_shell_angle.png")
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
    # Paths relative to the export folder and the scenario's to the repository: no machine paths
    # in the JSON, which validation/wear/liggghts/ keeps.
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    scenario = os.path.abspath(info.get("scenario", ""))
    res = {"export_dir": os.path.basename(os.path.abspath(d)),
           "scenario": os.path.relpath(scenario, root) if scenario.startswith(root + os.sep) else
           os.path.basename(scenario), "overrides": info.get("overrides", []),
           "balls": info.get("balls"), "speed_rpm": info.get("speed_rpm"),
           "liggghts_dir": os.path.relpath(os.path.abspath(lig_dir), os.path.abspath(d)),
           "millsim_file": os.path.relpath(os.path.abspath(ms_file), os.path.abspath(d)) if ms else None,
           "liggghts_steps": [a.from_step, step], "window_s": window_s,
           "revolutions": window_s * info["omega_rad_s"] / (2 * math.pi), "shell_radius_m": R,
           "liggghts_meshes": {s: lig[s]["stl"] for s in lig}, "checks": checks, "totals_m3": {},
           "ratio_millsim_over_liggghts": {}}

    # LIGGGHTS' totals at its series dumps (-var wear_dump_steps): how steadily the wear grows.
    # And per triangle (STL order) from step 0 to the last step, for the errors of the profiles.
    series = {}
    tri_series = {}
    for s in SURFACES:
        files = dump_files(lig_dir, f"wear_series_{s}")
        for st in sorted(files):
            _, arr = read_mesh_vtk(files[st])
            series.setdefault(st, {})[s] = float((arr["wear"] * arr["area"]).sum())
            if s in lig and 0 < st < step and not a.from_step:
                order = np.argsort(arr["meshid"].astype(int))
                tri_series.setdefault(s, []).append((st, (arr["wear"] * arr["area"])[order]))
    for s, ts in tri_series.items():
        ts.insert(0, (0, np.zeros_like(lig[s]["volume_m3"])))
        ts.append((step, lig[s]["volume_m3"]))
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

    # Lifters: faces, the leading face's profile over the height above the shell and the profile
    # round the section, in bins of the mesh's strips (the distinct vertex positions along them).
    codes = {}
    if "lifters" in lig:
        lt = lig["lifters"]
        codes["liggghts"] = dict(lt, lifter=lifter_components(lt["verts_body_m"]),
                                 series=tri_series.get("lifters"))
    if "lifters" in ms and "lifters" in lig:
        codes["millsim"] = dict(ms["lifters"], series=None)
    if "millsim" in codes and len(codes["millsim"]["lifter"]) == len(codes["liggghts"]["lifter"]):
        checks["lifter_numbering_agrees"] = bool(np.array_equal(codes["millsim"]["lifter"],
                                                                codes["liggghts"]["lifter"]))
    res["lifters"] = {}
    geo = None
    if codes:
        # The bars' frame and section from LIGGGHTS' STL: its vertices, bar centres and faces.
        g = codes["liggghts"]
        centres = {int(k): math.radians(mean_angle_deg(g["verts_body_m"][g["lifter"] == k].reshape(-1, 3)))
                   for k in np.unique(g["lifter"])}
        g_face = lifter_faces(g["centroid_m"], g["normal"])
        vu, vv = bar_frame(g["verts_body_m"], g["lifter"], centres, R)
        corners, lengths = section_corners(vu, vv, g_face)
        s_vert = section_position(vu, vv, g_face, corners, lengths)
        h = float(max(corners["trailing_top"][1], corners["leading_top"][1]))
        height_edges = (strip_edges(vv[g_face == "leading"]) if a.height_bins == 0 else
                        np.linspace(0.0, h, a.height_bins + 1))
        # One set of edges per face, so that no bin straddles a corner.
        section_edges = strip_edges(np.concatenate([s_vert[g_face == f].ravel()
                                                    for f in ("trailing", "top", "leading")]))
        geo = {"height_m": h, "face_lengths_m": lengths,
               "corners_uv_m": {k: [float(x) for x in c] for k, c in corners.items()},
               "bar_centre_deg": [math.degrees(centres[k]) for k in sorted(centres)],
               "height_bins_m": [float(x) for x in height_edges],
               "section_bins_m": [float(x) for x in section_edges]}
        # The lowest point of an upright side face (u constant) that the smallest ball can touch
        # while it rests on the shell: its centre at R - r from the axis and r from the face, the
        # contact at the centre's height. Below it a face is worn only by balls lifted off the shell.
        bp = os.path.join(d, "balls.data")
        if os.path.exists(bp):
            r = float(ball_diameters(bp).min()) / 2.0
            geo["ball_radius_min_m"] = r
            for f, base in (("leading", "leading_base"), ("trailing", "trailing_base")):
                top = corners[f + "_top"]
                if abs(top[0] - corners[base][0]) < 1e-6:
                    q = (R - r) ** 2 - (abs(top[0]) + r) ** 2
                    if q > 0:
                        geo[f"{f}_lowest_contact_m"] = float(R - math.sqrt(q))
        res["lifter_geometry"] = geo
    for code, c in codes.items():
        face = lifter_faces(c["centroid_m"], c["normal"])
        cc = centres
        if code != "liggghts" and not checks.get("lifter_numbering_agrees"):
            # Its own bars' centres, from the mean of their centroids (on the centre line of a
            # mesh symmetric about it).
            cc = {int(k): math.radians(mean_angle_deg(c["centroid_m"][c["lifter"] == k]))
                  for k in np.unique(c["lifter"])}
        cu, cv = bar_frame(c["centroid_m"], c["lifter"], cc, R)
        s_pos = section_position(cu, cv, face, corners, lengths)
        total = float(c["volume_m3"].sum())
        by_face = {f: float(c["volume_m3"][face == f].sum())
                   for f in ("leading", "top", "trailing", "cap", "other")}
        depth_by_face = {f: float(c["volume_m3"][face == f].sum() / c["area_m2"][face == f].sum())
                         for f in ("leading", "top", "trailing", "cap") if (face == f).any()}
        lead = face == "leading"
        side = np.isfinite(s_pos)
        ser = lambda sel: None if c["series"] is None else [(st, v[sel]) for st, v in c["series"]]
        per_lifter = {int(k): float(c["volume_m3"][c["lifter"] == k].sum()) for k in np.unique(c["lifter"])}
        angles = [mean_angle_deg(c["centroid_m"][c["lifter"] == k]) for k in np.unique(c["lifter"])]
        res["lifters"][code] = {
            "angle_deg": angles,
            "volume_by_face_m3": by_face,
            "fraction_by_face": {f: (v / total if total else float("nan")) for f, v in by_face.items()},
            "mean_depth_by_face_m": depth_by_face,
            "volume_by_lifter_m3": per_lifter,
            "leading_face_triangles": int(lead.sum()),
            "leading_profile": binned_depth(cv[lead], c["area_m2"][lead], c["volume_m3"][lead],
                                            height_edges, c["lifter"][lead], ser(lead)),
            "section_profile": binned_depth(s_pos[side], c["area_m2"][side], c["volume_m3"][side],
                                            section_edges, c["lifter"][side], ser(side))}

    # Shell: worn depth over the angle in the mill frame, and folded over the lifter spacing about
    # the first bar's centre line (-sector/2 .. sector/2, positive ahead of the bar, on its
    # leading side), the sectors between the bars as the groups of binned_depth.
    n_lifters = int(codes["liggghts"]["lifter"].max() + 1) if "liggghts" in codes else (
        int(ms["lifters"]["lifter"].max() + 1) if "lifters" in ms else 1)
    sector = 360.0 / max(n_lifters, 1)
    bar0 = geo["bar_centre_deg"][0] if geo else 0.0
    res["shell"] = {"bin_deg": a.shell_bin_deg, "sector_deg": sector, "folded_about_deg": bar0}
    if geo:
        c0 = corners
        res["shell"]["bar_foot_deg"] = [math.degrees(math.atan2(c0["trailing_base"][0], R)),
                                        math.degrees(math.atan2(c0["leading_base"][0], R))]
    for code, c in (("liggghts", lig.get("shell")), ("millsim", ms.get("shell"))):
        if c is None:
            continue
        th = shell_angle_deg(c["centroid_m"])
        rel = (th - bar0 + 0.5 * sector) % 360.0
        sec = np.floor(rel / sector).astype(int) % max(n_lifters, 1)
        folded = rel % sector - 0.5 * sector
        full_edges = np.arange(0.0, 360.0 + 1e-9, a.shell_bin_deg)
        half = 0.5 * sector
        fold_edges = np.arange(-half, half + 1e-9, a.shell_bin_deg)
        sr = tri_series.get("shell") if code == "liggghts" else None
        full = binned_depth(th, c["area_m2"], c["volume_m3"], full_edges, series=sr)
        fold = binned_depth(folded, c["area_m2"], c["volume_m3"], fold_edges, sec, sr)
        res["shell"][code] = {"by_angle": full, "folded": fold}

    print_report(res, info)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=2)
    if a.plots:
        plot(res, a.plots)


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
        print("  mean worn depth by face: " + ", ".join(f"{f} {v:.3e} m" for f, v in L["mean_depth_by_face_m"].items()))
        print(f"  leading face ({L['leading_face_triangles']} triangles), mean worn depth by height above the shell"
              " (+- standard error over the bars" + ("; +- from the series" if code == "liggghts" else "") + "):")
        for b in L["leading_profile"]:
            err = f" +- {b['depth_sem_groups_m']:.2e}" if "depth_sem_groups_m" in b else ""
            if "depth_sigma_series_m" in b:
                err += f" (series +- {b['depth_sigma_series_m']:.2e})"
            print(f"    {1e3 * b['lo']:5.2f}-{1e3 * b['hi']:5.2f} mm ({b['triangles']:3d} tri): {b['depth_m']:.4e}"
                  f"{err} m; by lifter " + ", ".join(f"{v:.3e}" for v in b["depth_by_group_m"].values()))
    if "lifter_geometry" in res and len(res["lifters"]) == 2:
        lg, lm = (res["lifters"][c]["section_profile"] for c in ("liggghts", "millsim"))
        L = res["lifter_geometry"]["face_lengths_m"]
        print(f"Round the section (trailing face 0-{1e3 * L['trailing']:.1f} mm, top to "
              f"{1e3 * (L['trailing'] + L['top']):.1f} mm, leading face to "
              f"{1e3 * sum(L.values()):.1f} mm), mean depth (m) LIGGGHTS, millsim, ratio:")
        for bg, bm in zip(lg, lm):
            r = bm["depth_m"] / bg["depth_m"] if bg["depth_m"] > 0 else float("nan")
            print(f"    {1e3 * bg['lo']:5.2f}-{1e3 * bg['hi']:5.2f} mm: {bg['depth_m']:.3e}, {bm['depth_m']:.3e}, {r:.3f}")
    for code in ("liggghts", "millsim"):
        if code in res["shell"]:
            fold = res["shell"][code]["folded"]
            deep = max(fold, key=lambda b: b["depth_m"])
            print(f"Shell, {code}: folded over {res['shell']['sector_deg']:.0f} deg, depth "
                  f"{min(b['depth_m'] for b in fold):.3e} .. {deep['depth_m']:.3e} m "
                  f"(deepest at {deep['lo']:.0f}-{deep['hi']:.0f} deg from a bar's centre line, + ahead)")


def plot(res, prefix):
    """PREFIX_lifter_profile.png (the leading faces' depth over the height above the shell),
    PREFIX_lifter_section.png (round the bars' section), PREFIX_shell_angle.png (over the shell's
    angle, and folded over the lifter spacing); each with the ratio millsim / LIGGGHTS under it."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    style = {"liggghts": dict(color="tab:blue", marker="o", label="LIGGGHTS 3.8"),
             "millsim": dict(color="tab:red", marker="s", label="millsim")}
    case = (f"{res.get('scenario') or 'the scenario'}"
            + (f" ({', '.join(res['overrides'])})" if res.get("overrides") else "")
            + (f", {res['balls']} balls" if res.get("balls") else "")
            + (f", {res['speed_rpm']:.1f} rpm" if res.get("speed_rpm") else "")
            + f"; both codes from the same exported state over {res['revolutions']:.3g} revolution(s)"
            " with Finnie wear (LIGGGHTS 3.8's form, the same k).")

    def bin_points(rows, x_scale=1e3):
        x = np.array([0.5 * (b["lo"] + b["hi"]) for b in rows]) * x_scale
        hw = np.array([0.5 * (b["hi"] - b["lo"]) for b in rows]) * x_scale
        y = np.array([b["depth_m"] for b in rows])
        e = np.array([b.get("depth_sem_groups_m", np.nan) for b in rows])
        return x, hw, y, e

    def ratio_panel(ax, prof, scale=1e3):
        if len(prof) < 2:
            ax.set_visible(False)
            return
        xl, _, yl, el = bin_points(prof["liggghts"], scale)
        xm, _, ym, em = bin_points(prof["millsim"], scale)
        common = [i for i, x in enumerate(xl) if np.any(np.isclose(xm, x))]
        j = [int(np.argmin(np.abs(xm - xl[i]))) for i in common]
        yl, el, xl = yl[common], el[common], xl[common]
        ym, em = ym[j], em[j]
        ok = yl > 0
        r = np.where(ok, ym / np.where(ok, yl, 1.0), np.nan)
        re = r * np.sqrt((em / np.where(ym > 0, ym, np.inf)) ** 2 + (el / np.where(ok, yl, np.inf)) ** 2)
        ax.errorbar(xl, r, yerr=re, fmt="D", color="k", ms=4, capsize=2, lw=1)
        ax.axhline(1.0, color="grey", lw=0.8)
        ax.set_ylim(0.0, min(2.5, max(1.5, float(np.nanmax(r + re)) * 1.05)) if np.isfinite(r).any() else 2.0)
        ax.set_ylabel("millsim / LIGGGHTS")
        ax.grid(alpha=0.3)

    def depth_panel(ax, prof, scale=1e3, offset=0.0):
        ymax = 0.0
        for k, (code, rows) in enumerate(prof.items()):
            x, hw, y, e = bin_points(rows, scale)
            dx = offset * (k - 0.5 * (len(prof) - 1))
            ax.errorbar(x + dx, 1e9 * y, xerr=hw, yerr=1e9 * e, fmt=style[code]["marker"], ms=5,
                        color=style[code]["color"], label=style[code]["label"], capsize=3,
                        elinewidth=1, lw=0)
            ymax = max(ymax, float(np.nanmax(1e9 * (y + np.nan_to_num(e)))))
        ax.set_ylim(0.0, 1.22 * ymax if ymax > 0 else 1.0)  # room for the legend and labels
        ax.set_ylabel("mean worn depth (nm)")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left")

    def caption(fig, text):
        import textwrap
        fig.text(0.01, 0.005, textwrap.fill(text, 118), fontsize=7, va="bottom", ha="left")

    geo = res.get("lifter_geometry")
    if res["lifters"] and geo:
        n_bars = len(geo["bar_centre_deg"])
        err_text = (f"Error bars: the standard error of the mean of the {n_bars} bars (their scatter "
                    "/ sqrt(bars)); horizontal bars: the strip of the mesh each point averages.")
        # The leading faces over the height.
        prof = {c: L["leading_profile"] for c, L in res["lifters"].items()}
        fig, (ax, axr) = plt.subplots(2, 1, figsize=(7.0, 6.4), sharex=True,
                                      gridspec_kw=dict(height_ratios=(3, 1.2)))
        depth_panel(ax, prof, offset=0.12)
        h = geo["height_m"]
        for a_ in (ax, axr):
            a_.axvline(1e3 * h, color="grey", ls="--", lw=1)
        ax.text(1e3 * h, ax.get_ylim()[1] * 0.97, "top edge ", ha="right", va="top", fontsize=8, color="grey")
        low = geo.get("leading_lowest_contact_m")
        if low:
            for a_ in (ax, axr):
                a_.axvspan(0.0, 1e3 * low, color="0.92", zorder=0)
            ax.text(0.5e3 * low, ax.get_ylim()[1] * 0.55,
                    f"below {1e3 * low:.1f} mm: out of reach of a\n{2e3 * geo['ball_radius_min_m']:.0f}-mm ball "
                    "resting on the shell", ha="center", va="center", fontsize=8, color="0.3")
        ratio_panel(axr, prof)
        axr.set_xlabel("height above the shell (mm)")
        axr.set_xlim(0.0, 1.04e3 * h)
        ax.set_title("Wear of the lifter bars' leading faces over their height\n"
                     f"mean of the {n_bars} bars over the mill length, one point per strip", fontsize=10)
        caption(fig, f"{case} Depth: worn volume over area of the leading-face triangles in each strip. "
                + err_text)
        fig.tight_layout(rect=(0.0, 0.07, 1.0, 1.0))
        fig.savefig(prefix + "_lifter_profile.png", dpi=120)
        plt.close(fig)

        # Round the section: trailing face up, top, leading face down.
        prof = {c: L["section_profile"] for c, L in res["lifters"].items()}
        L = geo["face_lengths_m"]
        c1, c2, c3 = L["trailing"], L["trailing"] + L["top"], L["trailing"] + L["top"] + L["leading"]
        fig, (ax, axr) = plt.subplots(2, 1, figsize=(8.0, 6.4), sharex=True,
                                      gridspec_kw=dict(height_ratios=(3, 1.2)))
        depth_panel(ax, prof, offset=0.12)
        for a_ in (ax, axr):
            for x in (c1, c2):
                a_.axvline(1e3 * x, color="grey", ls="--", lw=1)
        top = ax.get_ylim()[1]
        for f in ("trailing", "leading"):
            low = geo.get(f"{f}_lowest_contact_m")
            if low:
                span = (0.0, low) if f == "trailing" else (c3 - low, c3)
                for a_ in (ax, axr):
                    a_.axvspan(1e3 * span[0], 1e3 * span[1], color="0.92", zorder=0)
                ax.text(0.5e3 * sum(span), top * 0.5, f"out of reach of a\nball on the shell\n"
                        f"(below {1e3 * low:.1f} mm)", ha="center", va="center", fontsize=8, color="0.3")
        for x0, x1, name in ((0.0, c1, "trailing face\n(foot to top)"), (c1, c2, "top"),
                             (c2, c3, "leading face\n(top to foot)")):
            ax.text(0.5e3 * (x0 + x1), top * 0.97, name, ha="center", va="top", fontsize=8, color="0.3")
        ax.legend(loc="center")
        ratio_panel(axr, prof)
        axr.set_xlabel("position round the bar's section from the foot of the trailing face (mm)")
        axr.set_xlim(0.0, 1e3 * c3)
        ax.set_title("Wear round the lifter bars' section\n"
                     f"mean of the {n_bars} bars over the mill length, one point per strip", fontsize=10)
        caption(fig, f"{case} The mill turns towards the leading face. " + err_text)
        fig.tight_layout(rect=(0.0, 0.07, 1.0, 1.0))
        fig.savefig(prefix + "_lifter_section.png", dpi=120)
        plt.close(fig)

    codes = [c for c in ("liggghts", "millsim") if c in res["shell"]]
    if codes:
        sh = res["shell"]
        fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(8.0, 8.6),
                                         gridspec_kw=dict(height_ratios=(2.2, 2.2, 1.1)))
        for code in codes:
            b = sh[code]["by_angle"]
            d = [1e9 * x["depth_m"] for x in b]
            a1.step([x["lo"] for x in b] + [b[-1]["hi"]], d + d[-1:], where="post",
                    color=style[code]["color"], label=style[code]["label"], lw=1.2)
        for ang in (geo["bar_centre_deg"] if geo else []):
            a1.axvline(ang % 360.0, color="grey", ls=":", lw=1)
        a1.set_xlim(0.0, 360.0)
        a1.set_xticks(np.arange(0, 361, 45))
        a1.set_xlabel("angle round the shell in the mill's frame (deg, counter-clockwise from +x; "
                      "dotted: lifter bars)")
        prof = {c: sh[c]["folded"] for c in codes}
        depth_panel(a2, prof, scale=1.0, offset=0.25)
        if "bar_foot_deg" in sh:
            for a_ in (a2, a3):
                a_.axvspan(*sh["bar_foot_deg"], color="0.85", zorder=0)
            a2.text(0.0, a2.get_ylim()[1] * 0.97, "bar", ha="center", va="top", fontsize=8, color="0.3")
        half = 0.5 * sh["sector_deg"]
        a2.text(0.99, 0.97, "leading side (ahead of the bar) →", transform=a2.transAxes, ha="right",
                va="top", fontsize=8, color="0.3")
        a2.legend(loc="upper left")
        ratio_panel(a3, prof, scale=1.0)
        for a_ in (a2, a3):
            a_.set_xlim(-half, half)
        a3.set_xlabel(f"angle from the nearest bar's centre line (deg, the {len(geo['bar_centre_deg']) if geo else 1}"
                      " sectors between bars folded onto one)")
        a1.set_ylabel("worn depth (nm)")
        a1.grid(alpha=0.3)
        a1.legend(loc="upper right")
        a1.set_title(f"Wear of the shell over its angle, {sh['bin_deg']:g}-degree bins\n"
                     "top: the whole shell; middle: folded over the lifter spacing", fontsize=10)
        caption(fig, f"{case} Depth: worn volume over area of the shell triangles in each bin, over the "
                "mill length. Folded: error bars are the standard error of the mean of the sectors "
                "between the bars; the grey band is the bar's foot.")
        fig.tight_layout(rect=(0.0, 0.06, 1.0, 1.0))
        fig.savefig(prefix + "_shell_angle.png", dpi=120)
        plt.close(fig)


if __name__ == "__main__":
    main()

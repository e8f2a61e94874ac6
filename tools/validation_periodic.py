"""The periodic-slice part of docs/validation.md (tools/validation_report.py), from the cached runs
in validation/periodic/ (scripts/validate_periodic.sh makes them):

- the SALA dry mill closed at two lengths and as two periodic slices: the torque per metre of a
  slice against the closed mills' torque per metre away from their end walls, and the end walls'
  share, from T(L) = a L + 2 b;
- the industrial ball mill of cases/industrial/ball-mill-slice.toml: its net power per metre
  against Morrell's C-model, its charge, and its cost.

Run alone, `--last-frame RUN_DIR OUT_CSV` writes the balls of a run's last VTK frame as CSV."""
import argparse
import csv
import glob
import json
import math
import os
import re
import struct
import sys
import tomllib

PERIODIC_DIR = "validation/periodic"
# Agreement "within the statistical error": the two estimates of the torque per metre differ by
# at most this many standard errors of their difference (two-sided 99.7 %).
SIGMA_GATE = 3.0


def read_summary(folder):
    path = os.path.join(folder, "summary.json")
    return json.load(open(path)) if os.path.exists(path) else None


def length_of(folder):
    """mill.length_m of the cached run, from its scenario.toml."""
    with open(os.path.join(folder, "scenario.toml"), "rb") as f:
        return float(tomllib.load(f)["mill"]["length_m"])


def sala_part(page, folder, outcomes):
    page.add("### Periodic slices of the SALA mill", "",
             "The SALA dry mill (cases/sala/dry.toml, 20 mm balls, J = 0.3, 75 % of critical) "
             "closed by its end walls at 0.45 m and 0.9 m, and as periodic slices of 0.1 m and "
             "0.2 m (`mill.axial_boundary = \"periodic\"`), each 10 s, averaged from 1.5 s over 8 "
             "revolutions. The standard errors are by batch means over lifter passages "
             "(docs/theory.md §5). A closed mill's torque is T(L) = a L + 2 b: a "
             "per metre away from the end walls, b what each end wall adds. Two lengths give a "
             "and b; a periodic slice measures a alone.", "")
    runs = {}
    for name in ("closed_045", "closed_090", "periodic_010", "periodic_020"):
        s = read_summary(os.path.join(folder, name))
        if s is not None:
            runs[name] = (s, length_of(os.path.join(folder, name)))
    if len(runs) < 4:
        page.add(f"**Not run**: {4 - len(runs)} of the four runs are missing from `{folder}`. "
                 "Run `bash scripts/validate_periodic.sh sala`.", "")
        outcomes.append(("periodic slices", "NOT RUN", ""))
        return
    page.add("| run | L (m) | balls | torque (N m) | per metre (N m/m) | stationary from (s) |",
             "|---|---|---|---|---|---|")
    for name, (s, L) in runs.items():
        page.add(f"| {name} | {L:.2f} | {s['balls']} | {s['torque_mean_Nm']:.3f} ± "
                 f"{s['torque_mean_se_Nm']:.3f} | {s['torque_mean_Nm'] / L:.2f} ± "
                 f"{s['torque_mean_se_Nm'] / L:.2f} | {s['steady_state_from_s']:.2f} |")
    page.add("")
    (s1, L1), (s2, L2) = runs["closed_045"], runs["closed_090"]
    T1, e1, T2, e2 = (s1["torque_mean_Nm"], s1["torque_mean_se_Nm"], s2["torque_mean_Nm"],
                      s2["torque_mean_se_Nm"])
    a = (T2 - T1) / (L2 - L1)
    ea = math.hypot(e1, e2) / (L2 - L1)
    two_b = T1 - a * L1
    e2b = math.hypot(e1 * L2 / (L2 - L1), e2 * L1 / (L2 - L1))
    # The slices' torque per metre, weighted by their errors.
    per_m = [(s["torque_mean_Nm"] / L, s["torque_mean_se_Nm"] / L)
             for n, (s, L) in runs.items() if n.startswith("periodic")]
    w = [1 / e ** 2 for _, e in per_m]
    ap = sum(wi * v for wi, (v, _) in zip(w, per_m)) / sum(w)
    eap = 1 / math.sqrt(sum(w))
    z = (ap - a) / math.hypot(ea, eap)
    ok = abs(z) <= SIGMA_GATE
    page.add("| estimate | torque per metre (N m/m) |", "|---|---|",
             f"| closed mills, a = (T(0.9) − T(0.45)) / 0.45 | {a:.2f} ± {ea:.2f} |",
             f"| periodic slices (weighted mean) | {ap:.2f} ± {eap:.2f} |",
             f"| difference / its standard error | {z:+.2f} (gate ±{SIGMA_GATE:.0f}: "
             f"{'pass' if ok else '**FAIL**'}) |", "")
    share = two_b / T1
    page.add(f"The two end walls together add 2b = {two_b:.3f} ± {e2b:.3f} N m, "
             f"{100 * share:+.1f} ± {100 * e2b / T1:.1f} % of the 0.45 m mill's torque"
             + (": within the statistical error of 8 revolutions." if abs(two_b) <= 2 * e2b
                else "."), "")
    plot_per_metre(runs, a, ea, ap, eap, os.path.join(page.figdir, "periodic_sala.png"))
    page.figure("periodic_sala.png", "SALA dry mill: torque per metre of closed mills and of "
                "periodic slices, ±1.96 standard errors")
    outcomes.append(("periodic slices", "within the statistical error" if ok else "**differ**",
                     f"slice {ap:.2f} ± {eap:.2f} against closed {a:.2f} ± {ea:.2f} N m/m; "
                     f"end walls {100 * share:+.1f} ± {100 * e2b / T1:.1f} %"))


def plot_per_metre(runs, a, ea, ap, eap, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for kind, marker in (("closed", "s"), ("periodic", "o")):
        pts = [(L, s["torque_mean_Nm"] / L, s["torque_mean_se_Nm"] / L)
               for n, (s, L) in runs.items() if n.startswith(kind)]
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[1.96 * p[2] for p in pts],
                    fmt=marker, capsize=4, label=f"{kind} ({'end walls' if kind == 'closed' else 'slice'})")
    xs = [0.05, 0.95]
    ax.fill_between(xs, a - 1.96 * ea, a + 1.96 * ea, alpha=0.15, color="C0",
                    label="closed, away from the end walls (a)")
    ax.axhline(a, color="C0", lw=1)
    ax.axhline(ap, color="C1", lw=1, ls="--", label="periodic, weighted mean")
    ax.set_xlabel("mill or slice length L (m)")
    ax.set_ylabel("torque per metre (N m/m)")
    ax.set_xlim(*xs)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def industrial_part(page, folder, outcomes):
    page.add("### An industrial mill as a periodic slice", "",
             "cases/industrial/ball-mill-slice.toml: a 5 m ball mill (diameter inside the liner "
             "plates) with 52 trapezoidal lifter bars 100 mm high (the ball-mill liner guideline "
             "of Rowland & Kjos: about 3.3 π D bars, twice the plates' thickness high), 60 mm "
             "steel balls at J = 0.3, 75 % of critical (14.2 rpm), as a slice four balls long "
             "(0.24 m) with periodic ends. Morrell's C-model (Morrell 1996; the scenario's "
             "`power_model_morrell_*`) is the reference of industrial ball-mill power: its net "
             "power is 1.26 × the charge-motion power of his continuum charge. Bond's and "
             "Rowland's kW per tonne of balls of plant mills (docs/theory.md §16) is the other.", "")
    s = read_summary(folder)
    if s is None:
        page.add(f"**Not run**: no `{folder}/summary.json`. Run "
                 "`bash scripts/validate_periodic.sh industrial` (about an hour on 2 cores).", "")
        outcomes.append(("industrial slice", "NOT RUN", ""))
        return
    L = length_of(folder)
    P, eP = s["power_net_W"], s.get("power_net_se_W") or float("nan")
    morrell, motion = s["power_model_morrell_W"], s["power_model_morrell_charge_motion_W"]
    window = s["averaging_window_s"]
    page.add("| quantity | value |", "|---|---|",
             f"| balls | {s['balls']} ({s['ball_mass_kg']:.0f} kg) |",
             f"| stationary from (MSER-5), window | {s['steady_state_from_s']:.2f} s, "
             f"{window[0]:.2f}–{window[1]:.2f} s ({s['revolutions_averaged']} revolutions) |",
             f"| torque, slice | {s['torque_mean_Nm'] / 1e3:.2f} ± "
             f"{s['torque_mean_se_Nm'] / 1e3:.2f} kN m |",
             f"| net power, slice | {P / 1e3:.1f} ± {eP / 1e3:.1f} kW |",
             f"| net power per metre of mill | {P / L / 1e3:.1f} ± {eP / L / 1e3:.1f} kW/m |",
             f"| Morrell C-model net, per metre | {morrell / L / 1e3:.1f} kW/m "
             f"(charge motion {motion / L / 1e3:.1f} kW/m) |",
             f"| millsim / Morrell net | {P / morrell:.3f} |",
             f"| millsim / Morrell charge motion | {P / motion:.3f} |",
             f"| Bond/Rowland (plant mills, kW per tonne of balls), per metre | "
             f"{s['power_model_bond_rowland_W'] / L / 1e3:.1f} kW/m (millsim / Bond/Rowland "
             f"{P / s['power_model_bond_rowland_W']:.3f}) |",
             f"| toe, shoulder (DEM) | {s['toe_angle_deg']:.0f}°, {s['shoulder_angle_deg']:.0f}° "
             f"(Morrell: {s['power_model_morrell_toe_deg']:.0f}°, "
             f"{s['power_model_morrell_shoulder_deg']:.0f}°) |",
             f"| scaled to an 8 m mill (cylinder only) | {8 * P / L / 1e6:.2f} MW |",
             f"| steps | {s['steps']} of {s['dt_s']:.3g} s |", "")
    timing_path = os.path.join(folder, "timing.json")
    if os.path.exists(timing_path):
        t = json.load(open(timing_path))
        rate = t["ball_steps_per_s"]
        whole = s["steps"] * s["balls"] / rate
        page.add(f"Cost: {rate:.3g} ball-steps/s alone on {t['threads']} threads, measured by "
                 f"continuing a copy of the run from its last checkpoint for {t['simulated_s']:.2f} s "
                 f"with nothing else running (`{t['command']}`): {t['wall_s']:.0f} s of wall time, so the whole "
                 f"{s['end_time_s']:.0f} s take about {whole / 60:.0f} min on 2 cores "
                 f"(`millsim info` estimates {t['info_estimate_s'] / 60:.0f} min). The cached "
                 f"run itself took {s['wall_time_s'] / 60:.0f} min, sharing the two cores with "
                 "other runs.", "")
    else:
        page.add(f"Cost: the cached run took {s['wall_time_s'] / 60:.0f} min on "
                 f"{s['threads']} threads ({s['ball_steps_per_s']:.3g} ball-steps/s).", "")
    frame = os.path.join(folder, "balls_last.csv")
    if os.path.exists(frame):
        plot_charge(frame, s, os.path.join(page.figdir, "periodic_industrial_charge.png"))
        page.figure("periodic_industrial_charge.png",
                    f"The 5 m mill's charge at t = {s['end_time_s']:.1f} s, seen along the axis "
                    "(ball centres, coloured by their position along the slice)")
    ratio = P / morrell
    outcomes.append(("industrial slice", f"millsim / Morrell net {ratio:.2f}",
                     f"{P / L / 1e3:.0f} kW/m against {morrell / L / 1e3:.0f} kW/m"))


def plot_charge(path, s, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = list(csv.DictReader(open(path)))
    x = [float(r["x_m"]) for r in rows]
    y = [float(r["y_m"]) for r in rows]
    z = [float(r["z_m"]) for r in rows]
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.add_patch(plt.Circle((0, 0), 2.5, fill=False, color="k", lw=1))
    ax.scatter(x, y, c=z, s=2, cmap="viridis")
    ax.set_aspect("equal")
    ax.set_xlim(-2.7, 2.7)
    ax.set_ylim(-2.7, 2.7)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def periodic_section(page, outcomes, folder=PERIODIC_DIR):
    page.add("## Periodic slices", "",
             "Cached runs in `validation/periodic/` (`bash scripts/validate_periodic.sh`; "
             "validation/periodic/README.md). The seam itself is verified in CI "
             "(tests/unit/dem/periodic_test.cpp, `SphDem.BallAndFluidMomentumConserved`, "
             "`FemCantilever.PeriodicStripBendsAsAPlate`, `cli.periodic_slice`, "
             "`cli.periodic_pulp`).", "")
    sala_part(page, os.path.join(folder, "sala"), outcomes)
    industrial_part(page, os.path.join(folder, "industrial"), outcomes)


def last_frame_balls(run_dir, out_csv):
    """The balls of the run's last VTK frame (appended raw data) as CSV."""
    frame = sorted(glob.glob(os.path.join(run_dir, "vtk", "balls_*.vtp")))[-1]
    b = open(frame, "rb").read()
    n = int(re.search(rb'NumberOfPoints="(\d+)"', b).group(1))
    off = int(re.search(rb'Name="Points" NumberOfComponents="3" format="appended" '
                        rb'offset="(\d+)"', b).group(1))
    data = b[b.index(b"_", b.index(b"<AppendedData")) + 1:]
    xyz = struct.unpack_from(f"<{3 * n}d", data, off + 8)
    with open(out_csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["x_m", "y_m", "z_m"])
        for i in range(n):
            w.writerow([f"{xyz[3 * i]:.5f}", f"{xyz[3 * i + 1]:.5f}", f"{xyz[3 * i + 2]:.5f}"])


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--last-frame", nargs=2, metavar=("RUN_DIR", "OUT_CSV"), required=True)
    args = ap.parse_args()
    last_frame_balls(*args.last_frame)
    sys.exit(0)

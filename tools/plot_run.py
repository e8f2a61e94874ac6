#!/usr/bin/python3
"""Plots of one millsim run folder: torque against time and against mill angle, and the energy terms.

Usage: /usr/bin/python3 tools/plot_run.py RUN_DIR [--allow-missing] [--compare OTHER_RUN_DIR]

Reads (README.md, the run folder):
  torque.csv            time_s,angle_deg,torque_Nm   the sampled (100 Hz) torque
  torque_full.csv       time_s,...,torque_Nm         optional: the torque at every time step
  torque_by_angle.csv   angle_deg,torque_Nm,samples  the mean torque in each angle bin
  energy.csv            time_s, then any columns     every column is plotted against time_s
  probes.csv (if any)   time_s, <probe>_von_mises_Pa, <probe>_acc_{x,y,z}_m_s2, ...   -> probes.png
                        or time_s, <probe>_pressure_Pa (pulp)                  -> probes.png
  spectra.csv (if any)  frequency_Hz, <probe>_acc_{x,y,z}_m_s2 ...   amplitude spectra of the
                        probes' acceleration (mill frame, single-sided peak, Hann) -> spectra.png
  collisions.csv (if any)  energy_low_J,energy_high_J,energy_mid_J, then per kind
                        <kind>_count,<kind>_energy_J,<kind>_fraction; first row the underflow bin
                        [0, min), last row the overflow bin [max, 1e300)   -> collisions.png
Writes torque_time.png, torque_angle.png and energy.png into RUN_DIR, and probes.png,
spectra.png and collisions.png where their CSV file is there. With --compare, also
compare_torque.png: this run's torque against mill angle and time beside the other run's (the wet
and the dry mill of one charge, say), each labelled with its scenario and mean torque.

Exits with status 1 and a one-line message naming the missing or unreadable files; with
--allow-missing it plots what it can and names what it skipped.
"""

import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402


class RunFileError(Exception):
    """A run file that is missing, empty or lacks a needed column."""


def read_table(path, required=()):
    """A CSV file as {column: numpy array}, in file order. Raises RunFileError with the reason."""
    if not os.path.isfile(path):
        raise RunFileError(f"{path}: missing")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise RunFileError(f"{path}: empty (no header row)")
    header = [name.strip() for name in rows[0]]
    data = [r for r in rows[1:] if r]
    for name in required:
        if name not in header:
            raise RunFileError(f"{path}: no column '{name}' (columns: {', '.join(header)})")
    if not data:
        raise RunFileError(f"{path}: header only, no data rows")
    try:
        values = np.array([[float(cell) for cell in r] for r in data], dtype=float)
    except ValueError as e:
        raise RunFileError(f"{path}: not numeric ({e})") from None
    if values.shape[1] != len(header):
        raise RunFileError(f"{path}: {values.shape[1]} values per row for {len(header)} columns")
    return {name: values[:, i] for i, name in enumerate(header)}


def plot_torque_time(run_dir):
    sampled = read_table(os.path.join(run_dir, "torque.csv"), ("time_s", "torque_Nm"))
    fig, ax = plt.subplots(figsize=(10, 4.5))
    full_path = os.path.join(run_dir, "torque_full.csv")
    if os.path.isfile(full_path):
        full = read_table(full_path, ("time_s", "torque_Nm"))
        ax.plot(full["time_s"], full["torque_Nm"], lw=0.4, color="0.65", label="every time step")
    label = "samples"
    if len(sampled["time_s"]) > 1:
        label = f"samples at {1.0 / float(np.median(np.diff(sampled['time_s']))):.4g} Hz"
    ax.plot(sampled["time_s"], sampled["torque_Nm"], lw=0.9, color="C0", label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("drive torque (N·m)")
    ax.set_title("Drive torque against time")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    return save(fig, run_dir, "torque_time.png")


def plot_torque_angle(run_dir):
    bins = read_table(os.path.join(run_dir, "torque_by_angle.csv"),
                      ("angle_deg", "torque_Nm", "samples"))
    angle, torque, count = bins["angle_deg"], bins["torque_Nm"], bins["samples"]
    filled = np.isfinite(torque) & (count > 0)
    fig, ax = plt.subplots(figsize=(10, 4.5))
    ax.plot(angle[filled], torque[filled], ".-", lw=0.8, ms=3, color="C0",
            label=f"mean in {len(angle)} bins of {360.0 / len(angle):g}°")
    if filled.any():
        # Sample-weighted mean of the bins = the mean over every averaged sample.
        mean = float(np.sum(torque[filled] * count[filled]) / np.sum(count[filled]))
        ax.axhline(mean, color="C3", lw=1.2, ls="--", label=f"mean {mean:.4g} N·m")
    ax.set_xlim(0.0, 360.0)
    ax.set_xticks(np.arange(0.0, 361.0, 45.0))
    ax.set_xlabel("mill angular position (°)")
    ax.set_ylabel("drive torque (N·m)")
    ax.set_title("Drive torque against mill angle")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    return save(fig, run_dir, "torque_angle.png")


def run_label(run_dir):
    """The run's scenario name and mean torque, from its summary.json (the folder name if none)."""
    path = os.path.join(run_dir, "summary.json")
    name = os.path.basename(os.path.normpath(run_dir))
    try:
        with open(path) as f:
            s = json.load(f)
    except (OSError, ValueError):
        return name
    scenario = os.path.splitext(os.path.basename(s.get("scenario", name)))[0]
    mean = s.get("torque_mean_Nm")
    pulp = s.get("torque_pulp_share_Nm")
    text = f"{scenario} ({name})"
    if isinstance(mean, (int, float)) and math.isfinite(mean):
        text += f": mean {mean:.4g} N·m"
    if isinstance(pulp, (int, float)) and math.isfinite(pulp):
        text += f", pulp's share {pulp:.3g} N·m"
    return text


def plot_comparison(run_dir, other_dir):
    """Two runs side by side (e.g. the wet and the dry mill of one charge): torque against mill
    angle (180 bins) and against time."""
    fig, (ax_a, ax_t) = plt.subplots(2, 1, figsize=(10, 8))
    for k, d in enumerate((run_dir, other_dir)):
        bins = read_table(os.path.join(d, "torque_by_angle.csv"),
                          ("angle_deg", "torque_Nm", "samples"))
        filled = np.isfinite(bins["torque_Nm"]) & (bins["samples"] > 0)
        ax_a.plot(bins["angle_deg"][filled], bins["torque_Nm"][filled], ".-", lw=0.8, ms=3,
                  color=f"C{k}", label=run_label(d))
        sampled = read_table(os.path.join(d, "torque.csv"), ("time_s", "torque_Nm"))
        ax_t.plot(sampled["time_s"], sampled["torque_Nm"], lw=0.8, color=f"C{k}",
                  label=run_label(d))
    ax_a.set_xlim(0.0, 360.0)
    ax_a.set_xticks(np.arange(0.0, 361.0, 45.0))
    ax_a.set_xlabel("mill angular position (°)")
    ax_a.set_ylabel("drive torque (N·m)")
    ax_a.set_title("Drive torque against mill angle")
    ax_t.set_xlabel("time (s)")
    ax_t.set_ylabel("drive torque (N·m)")
    ax_t.set_title("Drive torque against time (samples)")
    for ax in (ax_a, ax_t):
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    return save(fig, run_dir, "compare_torque.png")


def plot_energy(run_dir):
    energy = read_table(os.path.join(run_dir, "energy.csv"), ("time_s",))
    columns = [name for name in energy if name != "time_s"]
    if not columns:
        raise RunFileError(f"{os.path.join(run_dir, 'energy.csv')}: no column besides time_s")
    fig, ax = plt.subplots(figsize=(10, 5))
    for name in columns:
        ax.plot(energy["time_s"], energy[name], lw=1.0, label=name)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("value (units in the column names)")
    ax.set_title("Energy terms against time")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small", ncol=max(1, math.ceil(len(columns) / 8)))
    return save(fig, run_dir, "energy.png")


def plot_probes(run_dir):
    """probes.csv of an FE structure: von Mises stress and acceleration magnitude per probe."""
    probes = read_table(os.path.join(run_dir, "probes.csv"), ("time_s",))
    names = sorted({c[: -len("_von_mises_Pa")] for c in probes if c.endswith("_von_mises_Pa")})
    pressures = [c for c in probes if c.endswith("_pressure_Pa")]
    if not names and pressures:
        # The pulp's pressure probes (SPH, Shepard-interpolated at the probe points).
        fig, ax = plt.subplots(figsize=(10, 5))
        for c in pressures:
            ax.plot(probes["time_s"], [1e-3 * v for v in probes[c]], lw=0.8,
                    label=c[: -len("_pressure_Pa")])
        ax.set_xlabel("time (s)")
        ax.set_ylabel("pulp pressure (kPa, gauge)")
        ax.set_title("Pulp pressure probes")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
        return save(fig, run_dir, "probes.png")
    if not names:
        raise RunFileError(f"{os.path.join(run_dir, 'probes.csv')}: no probe columns")
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    t_ms = [1e3 * t for t in probes["time_s"]]
    for n in names:
        top.plot(t_ms, [1e-6 * v for v in probes[n + "_von_mises_Pa"]], lw=0.8, label=n)
        acc = [math.sqrt(x * x + y * y + z * z) for x, y, z in
               zip(probes[n + "_acc_x_m_s2"], probes[n + "_acc_y_m_s2"], probes[n + "_acc_z_m_s2"])]
        bottom.plot(t_ms, acc, lw=0.8, label=n)
    top.set_ylabel("von Mises stress (MPa)")
    top.set_title("Structure probes")
    bottom.set_ylabel("|acceleration| (m/s²), mill frame")
    bottom.set_xlabel("time (ms)")
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
    return save(fig, run_dir, "probes.png")


def plot_spectra(run_dir):
    """spectra.csv: amplitude spectrum of each probe's acceleration, one subplot per probe."""
    path = os.path.join(run_dir, "spectra.csv")
    spectra = read_table(path, ("frequency_Hz",))
    suffix = "_acc_x_m_s2"
    names = [c[: -len(suffix)] for c in spectra if c.endswith(suffix)]
    if not names:
        raise RunFileError(f"{path}: no <probe>_acc_x_m_s2 columns")
    for n in names:
        for axis in "yz":
            if f"{n}_acc_{axis}_m_s2" not in spectra:
                raise RunFileError(f"{path}: no column '{n}_acc_{axis}_m_s2'")
    keep = spectra["frequency_Hz"] > 0.0  # the 0 Hz bin is the mean, not a vibration
    f_khz = 1e-3 * spectra["frequency_Hz"][keep]
    fig, axes = plt.subplots(len(names), 1, figsize=(10, 2.2 + 2.3 * len(names)),
                             sharex=True, sharey=True, squeeze=False)
    for ax, n in zip(axes[:, 0], names):
        for axis in "xyz":
            amp = spectra[f"{n}_acc_{axis}_m_s2"][keep]
            # Zero amplitudes have no place on a log axis: leave gaps there.
            ax.plot(f_khz, np.where(amp > 0.0, amp, np.nan), lw=0.7, label=axis)
        ax.set_yscale("log")
        ax.set_ylabel("amplitude (m/s²)")
        ax.set_title(n, fontsize="medium")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="upper right", fontsize="small", ncol=3)
    axes[-1, 0].set_xlabel("frequency (kHz)")
    if len(f_khz):
        axes[-1, 0].set_xlim(0.0, float(f_khz[-1]))
    fig.suptitle("Shock waves: acceleration spectra at the structure probes\n"
                 "(mill frame, single-sided peak amplitude, Hann window)", fontsize="medium")
    return save(fig, run_dir, "spectra.png")


def plot_collisions(run_dir):
    """collisions.csv: collisions per impact-energy bin and the fraction above each energy."""
    path = os.path.join(run_dir, "collisions.csv")
    table = read_table(path, ("energy_low_J", "energy_high_J", "energy_mid_J"))
    kinds = [c[: -len("_count")] for c in table if c.endswith("_count")]
    if not kinds:
        raise RunFileError(f"{path}: no <kind>_count columns")
    low, high, mid = table["energy_low_J"], table["energy_high_J"], table["energy_mid_J"]
    if len(low) < 3:
        raise RunFileError(f"{path}: {len(low)} rows; wanted underflow, bins and overflow")
    inner = slice(1, -1)  # the first row is [0, min), the last [max, 1e300)
    edges = np.append(low[inner], high[inner][-1])
    if not (np.all(np.diff(edges) > 0.0) and np.allclose(high[inner][:-1], low[inner][1:])
            and edges[0] > 0.0):
        raise RunFileError(f"{path}: energy bins are not contiguous, increasing and positive")
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(10, 8), sharex=True)
    notes = []
    for i, kind in enumerate(kinds):
        count = table[kind + "_count"]
        total = float(np.sum(count))
        under, over = int(count[0]), int(count[-1])
        extra = []
        if under:
            extra.append(f"{under} below {edges[0]:.3g} J")
        if over:
            extra.append(f"{over} above {edges[-1]:.3g} J")
        label = f"{kind.replace('_', '–')}: {int(total)} collisions"
        if extra:
            label += " (" + ", ".join(extra) + ", not drawn)"
        color = f"C{i}"
        shown = np.where(count[inner] > 0, count[inner], np.nan)  # log axis: gaps at zero
        top.stairs(shown, edges, baseline=None, color=color, lw=1.2, label=label)
        top.plot(mid[inner], shown, "o", ms=2.5, color=color)
        if total > 0:
            # Fraction of all collisions of this kind (underflow and overflow included)
            # whose energy is at or above E, at every bin edge E from min to max.
            above = np.concatenate(([total - count[0]], total - count[0] - np.cumsum(count[inner])))
            bottom.plot(edges, above / total, ".-", lw=1.2, ms=3, color=color,
                        label=kind.replace("_", "–"))
        else:
            notes.append(f"{kind}: no collisions")
    top.set_xscale("log")
    top.set_yscale("log")
    top.set_ylabel("collisions per bin")
    top.legend(loc="best", fontsize="small")
    bottom.set_xscale("log")
    bottom.set_ylim(0.0, 1.02)
    bottom.set_xlim(edges[0], edges[-1])
    bottom.set_ylabel("fraction of collisions\nwith impact energy ≥ E")
    bottom.set_xlabel("normal impact energy E (J)")
    if bottom.get_legend_handles_labels()[0]:
        bottom.legend(loc="best", fontsize="small")
    if notes:
        bottom.text(0.01, 0.03, "; ".join(notes), transform=bottom.transAxes, fontsize="small")
    for ax in (top, bottom):
        ax.grid(True, which="both", alpha=0.3)
    top.set_title("Impact energy spectra (normal impact energy ½ m* v_n² at contact onset,"
                  " averaging window)", fontsize="medium")
    return save(fig, run_dir, "collisions.png")


def save(fig, run_dir, name):
    path = os.path.join(run_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", help="the run's output folder")
    parser.add_argument("--allow-missing", action="store_true",
                        help="plot what the files present allow instead of failing")
    parser.add_argument("--compare", metavar="OTHER_RUN_DIR",
                        help="also plot this run's torque beside another's (compare_torque.png)")
    args = parser.parse_args(argv)
    if not os.path.isdir(args.run_dir):
        print(f"plot_run.py: {args.run_dir}: no such folder", file=sys.stderr)
        return 1

    needed = ["torque.csv", "torque_by_angle.csv", "energy.csv"]
    missing = [n for n in needed if not os.path.isfile(os.path.join(args.run_dir, n))]
    if missing and not args.allow_missing:
        print(f"plot_run.py: {args.run_dir}: missing {', '.join(missing)}"
              " (is this a finished millsim run folder? --allow-missing plots the rest)",
              file=sys.stderr)
        return 1

    problems = []
    plots = [plot_torque_time, plot_torque_angle, plot_energy]
    if os.path.isfile(os.path.join(args.run_dir, "probes.csv")):
        plots.append(plot_probes)
    if os.path.isfile(os.path.join(args.run_dir, "spectra.csv")):
        plots.append(plot_spectra)
    if os.path.isfile(os.path.join(args.run_dir, "collisions.csv")):
        plots.append(plot_collisions)
    if args.compare:
        if not os.path.isdir(args.compare):
            print(f"plot_run.py: {args.compare}: no such folder (--compare)", file=sys.stderr)
            return 1
        plots.append(lambda d: plot_comparison(d, args.compare))
    for plot in plots:
        try:
            print(f"wrote {plot(args.run_dir)}")
        except RunFileError as e:
            problems.append(str(e))
    for p in problems:
        print(f"plot_run.py: {p}", file=sys.stderr)
    return 1 if problems and not args.allow_missing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

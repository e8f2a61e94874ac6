#!/usr/bin/python3
"""Post-processing of bench/liggghts/compare.sh: the same torque averaging for millsim and LIGGGHTS.

Both codes write block means of the drive torque over the same blocks of `sample_steps` steps
(millsim_export_liggghts run: time at the block end; LIGGGHTS fix ave/time: the step number at the
block end, step 0 being the export time). The mean torque is the mean of the blocks that lie in
the window [t0, t0 + n T], t0 = export time + skip, T = 2 pi / omega, n the largest whole number of
revolutions that fits in the shorter of the two series: the time average over n whole revolutions.

Usage: report.py EXPORT_DIR [--skip S] [--json OUT.json]
EXPORT_DIR holds export.json, millsim_run_t*.json / millsim_torque_t*.txt and liggghts_np*/
(liggghts_torque.txt, log.liggghts, time.txt written by compare.sh).
Needs numpy: run with /usr/bin/python3 (the first python3 on PATH may lack it).
"""
import argparse
import glob
import json
import math
import os
import re
import sys

import numpy as np


def load_millsim(path):
    data = np.loadtxt(path, comments="#", ndmin=2)
    return data[:, 0], data[:, 1]


def load_liggghts(path, t_export, dt):
    data = np.loadtxt(path, comments="#", ndmin=2)
    return t_export + data[:, 0] * dt, data[:, 1]


def window_stats(t, tq, t0, period, n_rev, block_s):
    """Mean over the blocks inside [t0, t0 + n_rev period], plus per-revolution means and a
    standard error from batch means over quarter revolutions (one lifter passage of four)."""
    eps = 1e-6 * block_s
    t1 = t0 + n_rev * period
    inside = (t - block_s >= t0 - eps) & (t <= t1 + eps)
    sel_t, sel = t[inside], tq[inside]
    out = {"mean_Nm": float(np.mean(sel)), "std_Nm": float(np.std(sel)), "blocks": int(sel.size),
           "window_s": [float(sel_t[0] - block_s), float(sel_t[-1])]}
    out["per_revolution_Nm"] = [
        float(np.mean(sel[(sel_t - block_s >= t0 + k * period - eps) & (sel_t <= t0 + (k + 1) * period + eps)]))
        for k in range(n_rev)]
    quarter = period / 4.0
    batches = [sel[(sel_t - block_s >= t0 + k * quarter - eps) & (sel_t <= t0 + (k + 1) * quarter + eps)]
               for k in range(4 * n_rev)]
    means = np.array([np.mean(b) for b in batches if b.size])
    out["stderr_Nm"] = float(np.std(means, ddof=1) / math.sqrt(means.size)) if means.size > 1 else float("nan")
    return out


def liggghts_timing(folder, balls):
    log = open(os.path.join(folder, "log.liggghts")).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log)
    if not m:
        raise SystemExit(f"report.py: no 'Loop time' line in {folder}/log.liggghts: did LIGGGHTS finish?")
    loop_s, procs, steps, atoms = float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))
    if atoms != balls:
        raise SystemExit(f"report.py: LIGGGHTS ended with {atoms} atoms of {balls}: balls were lost")
    res = {"code": "LIGGGHTS", "procs": procs, "steps": steps, "wall_time_s": loop_s,
           "ball_steps_per_s": steps * balls / loop_s}
    tfile = os.path.join(folder, "time.txt")
    if os.path.exists(tfile):  # "elapsed user system" of the whole process (GNU time)
        e, u, s = (float(x) for x in open(tfile).read().split()[-3:])
        res["process_wall_s"], res["process_cpu_s"] = e, u + s
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("export_dir")
    ap.add_argument("--skip", type=float, default=0.02,
                    help="seconds after the export time excluded from the averages (default 0.02)")
    ap.add_argument("--json", help="write the results here as well")
    a = ap.parse_args()
    d = a.export_dir
    info = json.load(open(os.path.join(d, "export.json")))
    t_exp, dt, omega, balls = info["export_time_s"], info["dt_s"], info["omega_rad_s"], info["balls"]
    period = 2.0 * math.pi / omega
    block_s = info["sample_steps"] * dt
    t0 = t_exp + a.skip

    series, timing = {}, {}
    for f in sorted(glob.glob(os.path.join(d, "millsim_run_t*.json"))):
        r = json.load(open(f))
        key = f"millsim_t{r['threads']}"
        timing[key] = r
        series[key] = load_millsim(os.path.join(d, r["torque_file"]))
    for folder in sorted(glob.glob(os.path.join(d, "liggghts_*np*"))):
        if not os.path.exists(os.path.join(folder, "liggghts_torque.txt")):
            continue
        key = os.path.basename(folder)
        timing[key] = liggghts_timing(folder, balls)
        series[key] = load_liggghts(os.path.join(folder, "liggghts_torque.txt"), t_exp, dt)
    if "millsim_t1" not in series or "liggghts_np1" not in series:
        raise SystemExit("report.py: need millsim_run_t1.json and liggghts_np1/ (the 1-core pair)")

    # Torque: the 1-core pair (the long runs) over the same whole revolutions.
    t_end = min(series[k][0][-1] for k in ("millsim_t1", "liggghts_np1"))
    n_rev = int(math.floor((t_end - t0) / period + 1e-9))
    result = {"export_time_s": t_exp, "window_start_s": t0, "period_s": period, "revolutions": n_rev,
              "timing": timing, "torque": {}}
    if n_rev < 1:
        print(f"report.py: only {t_end - t0:.3f} s after the skip, less than one revolution "
              f"({period:.3f} s): torques are averaged over the whole series, not whole revolutions",
              file=sys.stderr)
    for key in [k for k in ("millsim_t1", "liggghts_np1", "liggghts_fine_np1") if k in series]:
        t, tq = series[key]
        if n_rev >= 1:
            result["torque"][key] = window_stats(t, tq, t0, period, n_rev, block_s)
        else:
            sel = tq[t - block_s >= t0 - 1e-9]
            result["torque"][key] = {"mean_Nm": float(np.mean(sel)), "blocks": int(sel.size)}

    tm, tl = result["torque"]["millsim_t1"]["mean_Nm"], result["torque"]["liggghts_np1"]["mean_Nm"]
    result["torque_ratio_millsim_over_liggghts"] = tm / tl
    # liggghts_np*: the end walls as coarse fans (the fair comparison); liggghts_fine_np*: as
    # millsim's ring mesh.
    pairs = [("millsim_t1", "liggghts_np1"), ("millsim_t2", "liggghts_np2"),
             ("millsim_t1", "liggghts_fine_np1"), ("millsim_t2", "liggghts_fine_np2")]
    result["throughput_ratio"] = {
        f"{m}/{l}": timing[m]["ball_steps_per_s"] / timing[l]["ball_steps_per_s"]
        for m, l in pairs if m in timing and l in timing}

    print(f"Exported state: t = {t_exp:.4f} s, {balls} balls, dt = {dt:.4g} s, "
          f"{60.0 / period:.2f} rpm (T = {period:.4f} s)")
    print(f"Torque window: [{t0:.4f}, {t0 + max(n_rev, 0) * period:.4f}] s = {n_rev} whole revolution(s), "
          f"block means over {info['sample_steps']} steps")
    for key in result["torque"]:
        s = result["torque"][key]
        extra = ""
        if "per_revolution_Nm" in s:
            extra = (f"  (std of blocks {s['std_Nm']:.2f}, s.e. {s['stderr_Nm']:.2f}; per revolution "
                     + ", ".join(f"{v:.2f}" for v in s["per_revolution_Nm"]) + ")")
        print(f"  mean drive torque {key:17s} {s['mean_Nm']:8.3f} N m{extra}")
    print(f"  ratio millsim / LIGGGHTS  {tm / tl:.4f}  ({100.0 * (tm / tl - 1.0):+.2f} %)")
    print("Throughput (ball-steps per second of wall time, timed loop only):")
    for key, r in timing.items():
        cores = r.get("threads", r.get("procs"))
        unit = "thread(s)" if key.startswith("millsim") else "MPI rank(s)"
        cpu = r.get("cpu_time_s", r.get("process_cpu_s"))
        cpu_txt = f", {cpu:.0f} s CPU" if cpu is not None else ""
        print(f"  {key:17s} {cores} {unit:11s} {r['steps']:8d} steps in {r['wall_time_s']:8.1f} s"
              f"{cpu_txt}: {r['ball_steps_per_s']:.4g} ball-steps/s")
    for k, v in result["throughput_ratio"].items():
        m, l = (timing[x] for x in k.split("/"))
        cpu = ""
        if "cpu_time_s" in m and "process_cpu_s" in l:
            cpu = f" (CPU time per step: {(l['process_cpu_s'] / l['steps']) / (m['cpu_time_s'] / m['steps']):.2f})"
        print(f"  ratio {k}: {v:.2f}{cpu}")
    # Short repeats (compare.sh REPEATS=N): throughput only, codes alternated.
    repeats = {}
    for folder in sorted(glob.glob(os.path.join(d, "repeat_*"))):
        for f in sorted(glob.glob(os.path.join(folder, "millsim_run_t*.json"))):
            m = json.load(open(f))
            lf = os.path.join(folder, f"liggghts_np{m['threads']}")
            if not os.path.exists(os.path.join(lf, "log.liggghts")):
                continue
            lg = liggghts_timing(lf, balls)
            row = {"repeat": os.path.basename(folder), "millsim": m["ball_steps_per_s"],
                   "liggghts": lg["ball_steps_per_s"], "wall_ratio": m["ball_steps_per_s"] / lg["ball_steps_per_s"]}
            if "process_cpu_s" in lg:
                # CPU seconds per step: less sensitive to other load than wall time (not to cache
                # sharing); LIGGGHTS' includes its set-up of about a second.
                row["cpu_ratio"] = (lg["process_cpu_s"] / lg["steps"]) / (m["cpu_time_s"] / m["steps"])
            repeats.setdefault(m["threads"], []).append(row)
    result["repeats"] = repeats
    if repeats:
        print("Short repeats (codes alternated), millsim / LIGGGHTS throughput:")
        for cores, rows in sorted(repeats.items()):
            w = [r["wall_ratio"] for r in rows]
            c = [r["cpu_ratio"] for r in rows if "cpu_ratio" in r]
            print(f"  {cores} core(s): wall-time ratio " + ", ".join(f"{v:.2f}" for v in w)
                  + f" (median {np.median(w):.2f})"
                  + (f"; CPU-time ratio median {np.median(c):.2f}" if c else ""))
            for r in rows:
                print(f"    {r['repeat']}: millsim {r['millsim']:.4g}, LIGGGHTS {r['liggghts']:.4g} ball-steps/s")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""The validation report: docs/validation.md and its figures, from the files the runs wrote.

Usage: /usr/bin/python3 tools/validation_report.py [--gtest-json FILE] [--verify-dir DIR]
           [--studies-dir DIR]... [--out FILE] [--repo DIR] [--command TEXT] [--verification-exit N]

Reads (every number and figure of the page comes from these files, nothing is typed in):
  --gtest-json   the gtest JSON of the verification binary (`--gtest_output=json:FILE`, default
                 runs/validation/verification.json). Each test case may carry properties
                 `check_<n>`: a JSON string written by tests/support/record_check.hpp,
                   {"what", "value", "reference" (null for a bound), "unit", "error",
                    "error_kind" ("relative", "absolute", "deviation" or null), "limit",
                    "gate" (text), "gate_used" (|error| / tolerance, or the bound's share),
                    "passed", "source"},
                 and `series`: {"case", "title", "series": {name: [numbers]}} (the curves of a
                 `millsim verify` report). A test's pass/fail is its gtest result.
  --verify-dir   optional: DIR/*/verification.json written by `millsim verify FILE --out DIR/<x>`
                 (keys case, reference, passed, checks [{what, value, gate, passed}], series).
  --studies-dir  optional, may be given several times: <DIR>/<name>/study.csv of `millsim
                 sweep`, each study read from the first DIR that holds it (default runs/studies,
                 then validation/studies: the studies run here, then the committed cache that
                 `scripts/validation_report.sh --cache-studies` writes). One
                 row per case with a header. Read by column name; a missing column or an empty
                 cell is "no value". Used: `case`, `status` (only `completed` rows are results;
                 a file without `status` counts every row as completed), the varied keys
                 (`drive.fraction_of_critical`, `charge.filling_fraction`, `pulp.viscosity_Pa_s`,
                 `pulp.density_kg_m3`, `base`), and the summary scalars `power_net_W`,
                 `power_model_morrell_W`, `power_model_hogg_fuerstenau_W`, `torque_mean_Nm`,
                 `torque_std_Nm`, `fraction_of_critical`, `filling_fraction`, `toe_angle_deg`,
                 `shoulder_angle_deg`, `torque_pulp_share_Nm`. Where
                 <DIR>/<name>/cases/<case>/torque_by_angle.csv exists (angle_deg,torque_Nm,
                 samples), the profiles are plotted.
Writes --out (default docs/validation.md) and PNG figures in validation/ beside it.

The dry speed acceptance, evaluated on the dry-speed study (12 mm bars) and on dry-speed-6mm
(6 mm bars; the SALA lifters are not published), each on its own: every completed case with
0.5 <= phi <= 0.9 within +-15 % of Morrell's net power (power_model_morrell_W), the cases covering
phi = 0.5 and 0.9; and the trend: the simulated power rises over 50-70 % (least-squares slope > 0)
and flattens near 80-90 % (slope over 80-90 % below the slope over 50-70 %, but not a fall: not
below -FALL_LIMIT times it, so a power that peaks inside 80-90 % still flattens, one that drops
from 80 to 90 % as fast as it rose does not; Morrell's own ratio is +0.70).
"""

import argparse
import csv
import datetime
import glob
import json
import math
import os
import subprocess
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # its sibling modules, imported
import validation_periodic  # noqa: E402  (the periodic-slice section, validation/periodic/)
import validation_wear  # noqa: E402  (the liner-wear section, from validation/wear/)

DPI = 100
SYSTEMS = ["DEM", "FEM", "DEM–FEM", "SPH", "SPH–DEM", "SPH–FEM", "mill", "other"]
# Test suite name prefix -> system, first match wins (the longer prefixes first).
SUITE_SYSTEMS = [
    ("DemFem", "DEM–FEM"),
    ("SphDem", "SPH–DEM"),
    ("SphFem", "SPH–FEM"),
    ("Sph", "SPH"),
    ("Fem", "FEM"),
    ("Dem", "DEM"),
    ("ChungOoi", "DEM"),
    ("Mill", "mill"),
]
STUDIES = ["dry-speed", "dry-speed-6mm", "dry-lifter-height", "dry-filling", "wet-vs-dry",
           "pulp-viscosity", "pulp-density"]
MORRELL_BAND = 0.15  # the dry speed acceptance: within +-15 % of Morrell's C-model net power


def system_of_suite(suite):
    for prefix, system in SUITE_SYSTEMS:
        if suite.startswith(prefix):
            return system
    return "other"


def system_of_case_file(name):
    if name.startswith("sph-dem"):
        return "SPH–DEM"
    if name.startswith("sph-fem"):
        return "SPH–FEM"
    if name.startswith("sph"):
        return "SPH"
    return "other"


def fmt(x, digits=4):
    """A number for the table: 4 significant digits, '—' for none."""
    if x is None:
        return "—"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, float)):
        if not math.isfinite(x):
            return str(x)
        return f"{x:.{digits}g}"
    return str(x)


def fmt_error(check):
    e = check.get("error")
    if e is None:
        return "—"
    kind = check.get("error_kind")
    if kind == "relative":
        return f"{100.0 * e:+.3g} %"
    return f"{e:+.3g}" + (" " + check["unit"] if check.get("unit") and kind == "absolute" else "")


def md_cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


# ---------------------------------------------------------------------------------------------
# Verification: the gtest JSON and millsim verify reports


def gtest_text(value):
    """gtest 1.12 writes each byte of a non-ASCII UTF-8 property as its own code point: undo it."""
    try:
        return value.encode("latin-1").decode("utf-8")
    except (UnicodeEncodeError, UnicodeDecodeError):
        return value


def read_gtest(path):
    """[{suite, name, system, passed, skipped, failures, checks, series}] from a gtest JSON."""
    with open(path) as f:
        data = json.load(f)
    tests = []
    for suite in data.get("testsuites", []):
        for case in suite.get("testsuite", []):
            checks, series = [], []
            numbered = []
            for key, value in case.items():
                if key.startswith("check_"):
                    try:
                        n = int(key[len("check_"):])
                        numbered.append((n, json.loads(gtest_text(value))))
                    except (ValueError, TypeError):
                        print(f"validation_report: {path}: {suite['name']}.{case['name']}: "
                              f"property {key} is not JSON, skipped", file=sys.stderr)
                elif key == "series":
                    try:
                        series.append(json.loads(gtest_text(value)))
                    except (ValueError, TypeError):
                        pass
            checks = [c for _, c in sorted(numbered, key=lambda x: x[0])]
            failures = [f.get("failure", "") for f in case.get("failures", [])]
            skipped = case.get("result") == "SKIPPED" or case.get("status") == "NOTRUN"
            tests.append({
                "suite": suite["name"],
                "name": case["name"],
                "system": system_of_suite(suite["name"]),
                "passed": not failures and not skipped,
                "skipped": skipped,
                "failures": failures,
                "checks": checks,
                "series": series,
                "time": case.get("time", ""),
            })
    return data, tests


def read_verify_reports(folder):
    """The `millsim verify --out` reports as tests of the table (system from the folder name)."""
    tests = []
    for path in sorted(glob.glob(os.path.join(folder, "*", "verification.json"))):
        name = os.path.basename(os.path.dirname(path))
        try:
            with open(path) as f:
                rep = json.load(f)
        except (OSError, ValueError) as e:
            print(f"validation_report: {path}: unreadable ({e}), skipped", file=sys.stderr)
            continue
        checks = []
        for c in rep.get("checks", []):
            checks.append({"what": c.get("what"), "value": c.get("value"), "reference": None,
                           "unit": "", "error": None, "error_kind": None, "gate": c.get("gate"),
                           "gate_used": None, "passed": bool(c.get("passed")),
                           "source": rep.get("reference", "")})
        tests.append({
            "suite": "millsim verify",
            "name": f"{name} ({rep.get('case', '')})",
            "system": system_of_case_file(name),
            "passed": bool(rep.get("passed")),
            "skipped": False,
            "failures": [] if rep.get("passed") else ["a check failed"],
            "checks": checks,
            "series": [{"case": name, "title": rep.get("case", name),
                        "series": rep.get("series", {})}] if rep.get("series") else [],
            "time": "",
        })
    return tests


def gate_used(check):
    u = check.get("gate_used")
    return u if isinstance(u, (int, float)) and math.isfinite(u) else None


def plot_gate_use(tests, path):
    """Per test, the largest share of its gate any check used (1 = on the gate), log scale."""
    rows = []
    for t in tests:
        used = [gate_used(c) for c in t["checks"] if gate_used(c) is not None]
        if used:
            rows.append((f"{t['system']}: {t['suite']}.{t['name']}", max(used), t["passed"]))
    if not rows:
        return False
    fig, ax = plt.subplots(figsize=(9, 0.24 * len(rows) + 1.4))
    floor = 1e-6
    y = range(len(rows))
    values = [max(r[1], floor) for r in rows]
    colors = ["tab:green" if r[2] else "tab:red" for r in rows]
    ax.barh(list(y), values, color=colors, left=floor * 0.5)
    ax.set_xscale("log")
    ax.axvline(1.0, color="k", lw=1.0, ls="--", label="gate")
    ax.set_yticks(list(y))
    ax.set_yticklabels([r[0] for r in rows], fontsize=6)
    ax.invert_yaxis()
    ax.set_xlabel("largest |error| / tolerance of the test's checks (bounds: value / bound)")
    ax.set_title("How much of its gate each verification test uses (green passed, red failed)",
                 fontsize=9)
    ax.legend(loc="lower right", fontsize=7)
    ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return True


X_KEYS = ["t_s", "T", "r_over_R", "time_s", "x"]


def plot_series(entry, path):
    """One verification case's curves: the first of X_KEYS present against the others."""
    series = {k: v for k, v in entry.get("series", {}).items()
              if isinstance(v, list) and v and all(isinstance(x, (int, float)) for x in v)}
    if len(series) < 2:
        return False
    xkey = next((k for k in X_KEYS if k in series), next(iter(series)))
    x = series[xkey]
    ys = [k for k in series if k != xkey and len(series[k]) == len(x)]
    if not ys:
        return False
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for k in ys:
        ax.plot(x, series[k], marker="." if len(x) < 60 else None, label=k)
    ax.set_xlabel(xkey)
    ax.set_title(entry.get("title", entry.get("case", "")), fontsize=8)
    save_figure(fig, ax, path)
    return True


# ---------------------------------------------------------------------------------------------
# Studies


def to_number(text):
    if text is None:
        return None
    text = text.strip()
    if text == "":
        return None
    if text.lower() == "true":
        return 1.0
    if text.lower() == "false":
        return 0.0
    try:
        x = float(text)
    except ValueError:
        return None
    return x if math.isfinite(x) else None


def read_study(folders, name):
    """{path, dir, rows: [dict], completed: [dict], columns} of <folder>/<name>/study.csv for the
    first of folders that holds it, or None when none does."""
    for folder in folders:
        path = os.path.join(folder, name, "study.csv")
        if os.path.isfile(path):
            break
    else:
        return None
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = [dict(r) for r in reader]
        columns = reader.fieldnames or []
    for r in rows:
        r["_status"] = (r.get("status") or "completed").strip() if "status" in columns \
            else "completed"
    completed = [r for r in rows if r["_status"] == "completed"]
    return {"path": path, "dir": os.path.dirname(path), "rows": rows, "completed": completed,
            "columns": columns}


def column(rows, *names):
    """The first of names that the rows have, as (name, [number or None])."""
    for name in names:
        if any(to_number(r.get(name)) is not None for r in rows):
            return name, [to_number(r.get(name)) for r in rows]
    return None, [None] * len(rows)


def slope(points):
    """Least-squares slope of [(x, y)], None with fewer than two distinct x."""
    if len(points) < 2:
        return None
    n = len(points)
    mx = sum(p[0] for p in points) / n
    my = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mx) ** 2 for p in points)
    if sxx <= 0.0:
        return None
    return sum((p[0] - mx) * (p[1] - my) for p in points) / sxx


def in_window(x, lo, hi, eps=1e-9):
    return lo - eps <= x <= hi + eps


# The steepest decline over 80-90 % that still counts as flattening, as a fraction of the rise over
# 50-70 %: a power curve with its maximum inside 80-90 % has a small negative slope there.
FALL_LIMIT = 0.25


def speed_acceptance(phi, power, morrell):
    """The dry speed acceptance on a speed sweep: (verdict, lines, per-case rows)."""
    lines, cases = [], []
    pts = [(f, p, m) for f, p, m in zip(phi, power, morrell)
           if f is not None and p is not None and in_window(f, 0.5, 0.9)]
    if not pts:
        return "NOT EVALUATED", ["no completed case with 0.5 <= phi <= 0.9 has power_net_W"], cases
    pts.sort()
    band_ok = True
    for f, p, m in pts:
        if m is None or m <= 0.0:
            cases.append((f, p, m, None, False))
            band_ok = False
            continue
        dev = p / m - 1.0
        ok = abs(dev) <= MORRELL_BAND
        band_ok &= ok
        cases.append((f, p, m, dev, ok))
    covered = in_window(pts[0][0], 0.5, 0.5) and in_window(pts[-1][0], 0.9, 0.9)
    lines.append(f"band: {sum(1 for c in cases if c[4])} of {len(cases)} cases within "
                 f"±{100 * MORRELL_BAND:.0f} % of Morrell's net power"
                 + ("" if covered else f"; the cases cover φ = {pts[0][0]:g}–{pts[-1][0]:g}, "
                    "not 0.5–0.9"))
    low = slope([(f, p) for f, p, _ in pts if in_window(f, 0.5, 0.7)])
    high = slope([(f, p) for f, p, _ in pts if in_window(f, 0.8, 0.9)])
    m_low = slope([(f, m) for f, _, m in pts if m is not None and in_window(f, 0.5, 0.7)])
    m_high = slope([(f, m) for f, _, m in pts if m is not None and in_window(f, 0.8, 0.9)])
    if low is None or high is None:
        trend_ok = None
        lines.append("trend: not evaluated (needs two cases in 50–70 % and two in 80–90 %)")
    else:
        falls = low > 0.0 and high < -FALL_LIMIT * low
        trend_ok = low > 0.0 and high < low and not falls
        ratio = high / low if low != 0.0 else float("nan")
        mratio = (m_high / m_low) if (m_low and m_high is not None) else None
        word = ("falls" if falls else "flattens" if high < low else "does not flatten")
        lines.append(
            f"trend: slope dP/dφ {low:.4g} W per unit φ over 50–70 % ({'rises' if low > 0 else 'does not rise'}),"
            f" {high:.4g} W per unit φ over 80–90 % ({ratio:.2f} of the low-speed slope: "
            f"{word}); Morrell's own ratio "
            + (f"{mratio:.2f}" if mratio is not None else "—"))
    if not covered:
        verdict = "NOT EVALUATED" if band_ok and trend_ok is not False else "FAIL"
    elif trend_ok is None:
        verdict = "FAIL" if not band_ok else "NOT EVALUATED"
    else:
        verdict = "PASS" if band_ok and trend_ok else "FAIL"
    return verdict, lines, cases


def read_profiles(study_dir, rows):
    """{case: (angles, torques)} from the cases' torque_by_angle.csv where they exist."""
    out = {}
    for r in rows:
        case = (r.get("case") or "").strip()
        if not case:
            continue
        path = os.path.join(study_dir, "cases", case, "torque_by_angle.csv")
        if not os.path.isfile(path):
            continue
        try:
            with open(path, newline="") as f:
                data = list(csv.DictReader(f))
            a = [to_number(d.get("angle_deg")) for d in data]
            t = [to_number(d.get("torque_Nm")) for d in data]
            pts = [(x, y) for x, y in zip(a, t) if x is not None and y is not None]
            if pts:
                out[case] = ([p[0] for p in pts], [p[1] for p in pts])
        except OSError:
            continue
    return out


def mean_standard_error(study_dir, case):
    """Statistical error of a case's mean torque, by batch means: torque.csv's samples after
    analysis.settling_time_s cut into consecutive batches of one lifter passage (360° / lifter
    count of mill angle, 90° without lifters), SE = std of the batch means / sqrt(batches).
    Batches this long are nearly independent for a tumbling charge (the torque's memory is about
    one lifter passage); where they are not, the SE is low. None without torque.csv or with fewer
    than four batches."""
    path = os.path.join(study_dir, "cases", (case or "").strip(), "torque.csv")
    settling = scenario_value(study_dir, case, "analysis.settling_time_s") or 0.0
    lifters = scenario_value(study_dir, case, "mill.lifters.count") or 0
    span = 360.0 / lifters if lifters > 0 else 90.0
    try:
        with open(path, newline="") as f:
            data = list(csv.DictReader(f))
    except OSError:
        return None
    batches, current, start, last, turned = [], [], None, None, 0.0
    for d in data:
        t, a, q = to_number(d.get("time_s")), to_number(d.get("angle_deg")), to_number(d.get("torque_Nm"))
        if t is None or a is None or q is None or t <= settling:
            continue
        if last is not None:
            step = (a - last) % 360.0  # the angle is written modulo 360
            turned += step if step < 180.0 else step - 360.0
        last = a
        if start is None:
            start = turned
        if abs(turned - start) >= span:
            batches.append(sum(current) / len(current))
            current, start = [], turned
        current.append(q)
    if len(batches) < 4:
        return None
    m = sum(batches) / len(batches)
    var = sum((b - m) ** 2 for b in batches) / (len(batches) - 1)
    return (var / len(batches)) ** 0.5


def scenario_value(study_dir, case, key):
    """The value of a dotted scenario key in <study_dir>/cases/<case>/scenario.toml (the resolved
    scenario `millsim sweep` writes for each case), or None where the file or the key is missing."""
    path = os.path.join(study_dir, "cases", (case or "").strip(), "scenario.toml")
    try:
        with open(path, "rb") as f:
            node = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError):
        return None
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node if isinstance(node, (int, float)) and not isinstance(node, bool) else None


def peak_of(points):
    """(x, y) of the largest y over [(x, y)], None when empty."""
    return max(points, key=lambda p: p[1]) if points else None


def plot_morrell(ax, points):
    """Morrell's net power [(x, P_M)], sorted, as a line with its +-15 % band."""
    ax.plot([p[0] for p in points], [p[1] for p in points], "k-", label="Morrell C-model net power")
    ax.fill_between([p[0] for p in points], [(1 - MORRELL_BAND) * p[1] for p in points],
                    [(1 + MORRELL_BAND) * p[1] for p in points], color="0.85",
                    label=f"Morrell ±{100 * MORRELL_BAND:.0f} %")


def save_figure(fig, ax, path):
    """Legend and grid, then the PNG."""
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def plot_power_by_group(groups, morrell, xlabel, title, path):
    """Simulated power against x, one line per group {label: [(x, P)]}, with Morrell's curve
    [(x, P_M)] and its band."""
    fig, ax = plt.subplots(figsize=(6.5, 4.0))
    if morrell:
        m = sorted(morrell)
        plot_morrell(ax, m)
    for (label, pts), style in zip(groups.items(), ["ro-", "bs-", "g^-", "mv-", "cD-"]):
        pts = sorted(pts)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], style, label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("net power (W)")
    ax.set_title(title, fontsize=9)
    save_figure(fig, ax, path)


def plot_profiles(profiles, labels, title, path):
    if not profiles:
        return False
    fig, ax = plt.subplots(figsize=(6.5, 3.6))
    for case, (a, t) in profiles.items():
        ax.plot(a, t, lw=1.0, label=labels.get(case, case))
    ax.set_xlabel("mill angle (deg)")
    ax.set_ylabel("torque (N m)")
    ax.set_title(title, fontsize=9)
    save_figure(fig, ax, path)
    return True


def plot_power_vs(x, power, morrell, hf, xlabel, title, path):
    fig, ax = plt.subplots(figsize=(6.5, 4.0))
    order = sorted(range(len(x)), key=lambda i: x[i])
    xs = [x[i] for i in order]

    def pick(v):
        return [(x[i], v[i]) for i in order if v[i] is not None]

    m = pick(morrell)
    if m:
        plot_morrell(ax, m)
    h = pick(hf)
    if h:
        ax.plot([p[0] for p in h], [p[1] for p in h], "b--", label="Hogg & Fuerstenau")
    s = pick(power)
    if s:
        ax.plot([p[0] for p in s], [p[1] for p in s], "ro-", label="millsim (net power at the shell)")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("net power (W)")
    ax.set_title(title, fontsize=9)
    if xs:
        ax.set_xlim(min(xs) - 0.02 * (max(xs) - min(xs) + 1e-9),
                    max(xs) + 0.02 * (max(xs) - min(xs) + 1e-9))
    save_figure(fig, ax, path)


def plot_pulp_sweep(x, torque, power, xlabel, title, path, logx):
    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    t = sorted((a, b) for a, b in zip(x, torque) if a is not None and b is not None)
    ax.plot([p[0] for p in t], [p[1] for p in t], "ro-", label="mean torque")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("mean torque (N m)", color="r")
    if logx:
        ax.set_xscale("log")
    p = sorted((a, b) for a, b in zip(x, power) if a is not None and b is not None)
    if p:
        ax2 = ax.twinx()
        ax2.plot([q[0] for q in p], [q[1] for q in p], "bs--", label="net power")
        ax2.set_ylabel("net power (W)", color="b")
    ax.set_title(title, fontsize=9)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def trend_word(points):
    """'rises', 'falls' or 'is not monotone' over sorted (x, y) points."""
    pts = sorted(points)
    if len(pts) < 2:
        return "cannot be judged (fewer than two cases)"
    d = [b[1] - a[1] for a, b in zip(pts, pts[1:])]
    if all(v > 0 for v in d):
        return "rises monotonically"
    if all(v < 0 for v in d):
        return "falls monotonically"
    return "is not monotone"


# ---------------------------------------------------------------------------------------------
# The page


class Page:
    def __init__(self, figdir, figrel):
        self.lines = []
        self.figdir = figdir
        self.figrel = figrel
        self.figures = []

    def add(self, *lines):
        self.lines.extend(lines)

    def figure(self, name, caption):
        self.figures.append(name)
        self.add(f"![{caption}]({self.figrel}/{name})", "", f"*{caption}*", "")


def sweep_command(name):
    return (f"`build/release/millsim sweep cases/studies/{name}.toml --out runs/studies/{name}` "
            f"(or `bash scripts/validation_report.sh --studies`)")


def study_header(page, name, study, what, folders):
    page.add(f"### {name}", "", what, "")
    if study is None:
        page.add("**Not run**: no " + " or ".join(f"`{os.path.join(d, name, 'study.csv')}`"
                                                   for d in folders)
                 + f". Run it with {sweep_command(name)}.", "")
        return False
    counts = {}
    for r in study["rows"]:
        counts[r["_status"]] = counts.get(r["_status"], 0) + 1
    page.add(f"From `{study['path']}`: {len(study['rows'])} cases"
             + "".join(f", {v} {k}" for k, v in sorted(counts.items())) + ".", "")
    failed = [r for r in study["rows"] if r["_status"] == "failed"]
    for r in failed:
        msg = (r.get("message") or "").strip().splitlines()
        page.add(f"- failed case `{r.get('case', '?')}` (exit code {r.get('exit_code', '?')})"
                 + (f": {md_cell(msg[-1])}" if msg else ""))
    if failed:
        page.add("")
    if not study["completed"]:
        page.add(f"No completed case yet: continue with {sweep_command(name)}.", "")
        return False
    return True


def case_table(page, rows, keys):
    """Completed cases with the given (column, header) pairs, missing columns shown as '—'."""
    page.add("| case | " + " | ".join(h for _, h in keys) + " |",
             "|---|" + "---|" * len(keys))
    for r in rows:
        page.add(f"| {md_cell(r.get('case', ''))} | "
                 + " | ".join(fmt(to_number(r.get(k))) if k != "base" else md_cell(r.get(k, ""))
                              for k, _ in keys) + " |")
    page.add("")


def power_figure(page, rows, x_names, xlabel, title, fig, caption):
    """The varied key (first of x_names the rows have), simulated and Morrell power of the rows,
    and where the key has values the figure of power against it with the power models."""
    _, x = column(rows, *x_names)
    _, power = column(rows, "power_net_W")
    _, morrell = column(rows, "power_model_morrell_W")
    _, hf = column(rows, "power_model_hogg_fuerstenau_W")
    if any(v is not None for v in x):
        plot_power_vs([v if v is not None else float("nan") for v in x], power, morrell, hf,
                      xlabel, title, os.path.join(page.figdir, fig))
        page.figure(fig, caption)
    return x, power, morrell


def lifter_study_section(page, study, speed_study, outcomes):
    """The dry-lifter-height study with the dry-speed cases as its base height: power against
    speed per lifter height, where each height's power peaks, and the table."""
    height_key = "mill.lifters.height_m"
    phi_names = ("drive.fraction_of_critical", "fraction_of_critical")
    groups = {}  # height (m) -> {phi: row dict}
    for st, label in [(study, "dry-lifter-height"), (speed_study, "dry-speed")]:
        if st is None:
            continue
        rows = st["completed"]
        _, phi = column(rows, *phi_names)
        _, heights = column(rows, height_key)
        for r, f, h in zip(rows, phi, heights):
            if h is None:
                h = scenario_value(st["dir"], r.get("case"), height_key)
            if f is None or h is None or f in groups.get(h, {}):
                continue
            groups.setdefault(h, {})[f] = {
                "P": to_number(r.get("power_net_W")), "M": to_number(r.get("power_model_morrell_W")),
                "toe": to_number(r.get("toe_angle_deg")),
                "shoulder": to_number(r.get("shoulder_angle_deg")),
                "torque": to_number(r.get("torque_mean_Nm")), "study": label,
                "case": r.get("case", "")}
    if not groups:
        page.add(f"No completed case carries `{height_key}` and a speed.", "")
        outcomes.append(("dry-lifter-height", "run", "no case with a lifter height"))
        return
    morrell = {}
    for h in sorted(groups, reverse=True):
        for f, c in groups[h].items():
            if c["M"] is not None:
                morrell.setdefault(f, c["M"])
    plot_power_by_group(
        {f"millsim, lifters {1000 * h:g} mm": [(f, c["P"]) for f, c in g.items() if c["P"] is not None]
         for h, g in sorted(groups.items(), reverse=True)},
        list(morrell.items()), "fraction of critical speed",
        "Dry mill: net power against speed for each lifter height",
        os.path.join(page.figdir, "dry_lifter_height_power.png"))
    page.figure("dry_lifter_height_power.png", "Dry mill: net power against speed for each lifter "
                "height (12 mm from dry-speed), with Morrell's C-model, which has no lifter term")
    page.add("| lifter height (mm) | φ | millsim P (W) | Morrell (W) | P / Morrell − 1 | torque (N m) "
             "| toe (deg) | shoulder (deg) | study |", "|---|---|---|---|---|---|---|---|---|")
    summary = []
    for h, g in sorted(groups.items(), reverse=True):
        for f in sorted(g):
            c = g[f]
            dev = c["P"] / c["M"] - 1.0 if c["P"] is not None and c["M"] else None
            page.add(f"| {1000 * h:g} | {fmt(f)} | {fmt(c['P'])} | {fmt(c['M'])} | "
                     f"{'—' if dev is None else f'{100 * dev:+.1f} %'} | {fmt(c['torque'])} | "
                     f"{fmt(c['toe'])} | {fmt(c['shoulder'])} | {c['study']} |")
        pts = [(f, c["P"]) for f, c in g.items() if c["P"] is not None]
        peak = peak_of(pts)
        p75, p90 = g.get(0.75, {}).get("P"), g.get(0.9, {}).get("P")
        ratio = f"; P(0.90) / P(0.75) = {p90 / p75:.3f}" if p75 and p90 is not None else ""
        if peak is not None:
            summary.append(f"{1000 * h:g} mm: of the cases run, the power is largest at "
                           f"φ = {peak[0]:g} ({peak[1]:.4g} W){ratio}")
    page.add("")
    m75, m90 = morrell.get(0.75), morrell.get(0.9)
    if m75 and m90:
        summary.append(f"Morrell: P(0.90) / P(0.75) = {m90 / m75:.3f}")
    for line in summary:
        page.add(f"- {line}")
    page.add("")
    outcomes.append(("dry-lifter-height", "run", "; ".join(summary)))


def studies_section(page, studies_dirs, outcomes):
    page.add("## Mill studies", "",
             "The studies of `cases/studies/`, run by `millsim sweep` (net power at the shell, "
             "`power_net_W`, beside the classical power models that `summary.json` carries: "
             "Morrell's C-model net power `power_model_morrell_W` and Hogg & Fuerstenau "
             "`power_model_hogg_fuerstenau_W`, docs/theory.md §16). Only completed cases are "
             "plotted.", "")
    figdir = page.figdir
    studies = {n: read_study(studies_dirs, n) for n in STUDIES}

    # Dry power against speed: the dry speed acceptance, on the 12 mm bars of cases/sala/dry.toml
    # and on 6 mm bars (the SALA mill's lifter profile is not published: both are assumptions).
    for name, what, fig in [
            ("dry-speed", "Dry SALA mill (12 × 12 mm lifter bars, `cases/sala/dry.toml`), net "
             "power against speed, 50–90 % of critical. The dry speed acceptance: within ±15 % "
             "of Morrell's C-model net power across 50–90 % and its trend (rise, then flattening "
             "near 80–90 %).", "dry_speed_power.png"),
            ("dry-speed-6mm", "The same sweep on lifter bars 6 mm high (12 mm wide). The "
             "laboratory mill's lifter profile is not published; Morrell's model has no lifter "
             "term, so which verdict applies to the SALA mill depends on its lifters. Its 60, 75 "
             "and 90 % cases are dry-lifter-height's 6 mm cases (the same scenarios).",
             "dry_speed_6mm_power.png")]:
        s = studies[name]
        if not study_header(page, name, s, what, studies_dirs):
            outcomes.append((name, "NOT RUN", ""))
            continue
        rows = s["completed"]
        phi, power, morrell = power_figure(
            page, rows, ("drive.fraction_of_critical", "fraction_of_critical"),
            "fraction of critical speed", f"{name}: net power against speed", fig,
            f"{name}: simulated net power against speed, with Morrell's C-model (±15 % band) and "
            "Hogg & Fuerstenau")
        verdict, lines, cases = speed_acceptance(phi, power, morrell)
        page.add("| φ | millsim P (W) | Morrell (W) | P / Morrell − 1 | within ±15 % |",
                 "|---|---|---|---|---|")
        for f, p, m, dev, ok in cases:
            page.add(f"| {fmt(f)} | {fmt(p)} | {fmt(m)} | "
                     f"{'—' if dev is None else f'{100 * dev:+.1f} %'} | "
                     f"{'yes' if ok else 'no'} |")
        page.add("", f"**Acceptance: {verdict}**", "")
        for ln in lines:
            page.add(f"- {ln}")
        page.add("")
        outcomes.append((name, verdict, "; ".join(lines)))
        case_table(page, rows, [("drive.fraction_of_critical", "φ (key)"),
                                ("torque_mean_Nm", "torque (N m)"),
                                ("torque_std_Nm", "torque std (N m)"),
                                ("toe_angle_deg", "toe (deg)"),
                                ("shoulder_angle_deg", "shoulder (deg)"),
                                ("power_model_hogg_fuerstenau_W", "H&F (W)")])

    name = "dry-lifter-height"
    s = studies[name]
    if study_header(page, name, s, "Dry mill, lifter bars 6 and 3 mm high (12 mm wide) at 60, 75 "
                    "and 90 % of critical, beside dry-speed's 12 mm bars: does the speed of peak "
                    "power move with the lifters? The lifters are an assumption of "
                    "`cases/sala/dry.toml`; this is a sensitivity check, not a fit.",
                    studies_dirs):
        lifter_study_section(page, s, studies.get("dry-speed"), outcomes)
    else:
        outcomes.append((name, "NOT RUN", ""))

    name = "dry-filling"
    s = studies[name]
    if study_header(page, name, s, "Dry mill, net power against filling (20–40 %) at the default "
                    "speed. Expectation: the power rises with filling over this range, as "
                    "Morrell's model does (its maximum lies near J = 0.5, docs/theory.md §16.6).",
                    studies_dirs):
        rows = s["completed"]
        j, power, morrell = power_figure(
            page, rows, ("charge.filling_fraction", "filling_fraction"), "filling fraction J",
            "Dry mill: net power against filling", "dry_filling_power.png",
            "Dry mill: net power against filling, with the power models")
        pts = [(a, b) for a, b in zip(j, power) if a is not None and b is not None]
        word = trend_word(pts)
        ok = "met" if word == "rises monotonically" else "not met"
        page.add(f"The simulated power {word} with filling: expectation **{ok}**.", "")
        devs = [(a, b / m - 1.0) for a, b, m in zip(j, power, morrell)
                if a is not None and b is not None and m]
        if devs:
            page.add("Deviation from Morrell: " + ", ".join(f"J = {a:g}: {100 * d:+.1f} %"
                                                           for a, d in sorted(devs)) + ".", "")
        outcomes.append((name, f"trend {ok}", f"power {word}"))
        case_table(page, rows, [("charge.filling_fraction", "J (key)"), ("power_net_W", "P (W)"),
                                ("power_model_morrell_W", "Morrell (W)"),
                                ("power_model_hogg_fuerstenau_W", "H&F (W)"),
                                ("torque_mean_Nm", "torque (N m)")])
    else:
        outcomes.append((name, "NOT RUN", ""))

    name = "wet-vs-dry"
    s = studies[name]
    if study_header(page, name, s, "The same charge dry (`cases/sala/dry.toml`) and wet "
                    "(`cases/sala/wet-quick.toml`, slurry in the voids) at the default speed.",
                    studies_dirs):
        rows = s["completed"]
        labels = {r.get("case", ""): os.path.basename(r.get("base", "") or r.get("case", ""))
                  for r in rows}
        case_table(page, rows, [("base", "scenario"), ("torque_mean_Nm", "torque (N m)"),
                                ("torque_std_Nm", "torque std (N m)"),
                                ("power_net_W", "P (W)"),
                                ("power_model_morrell_W", "Morrell (W)"),
                                ("torque_pulp_share_Nm", "pulp share (N m)"),
                                ("toe_angle_deg", "toe (deg)"),
                                ("shoulder_angle_deg", "shoulder (deg)")])
        _, torque = column(rows, "torque_mean_Nm")
        dry = [t for r, t in zip(rows, torque) if t is not None and "dry" in (r.get("base") or r.get("case", ""))]
        wet = [t for r, t in zip(rows, torque) if t is not None and "wet" in (r.get("base") or r.get("case", ""))]
        if dry and wet:
            page.add(f"Wet against dry mean torque: {wet[0]:.4g} N m against {dry[0]:.4g} N m "
                     f"({100 * (wet[0] / dry[0] - 1):+.1f} %).", "")
            outcomes.append((name, "run", f"wet/dry torque {100 * (wet[0] / dry[0] - 1):+.1f} %"))
        else:
            outcomes.append((name, "run", "dry or wet case missing"))
        prof = read_profiles(s["dir"], rows)
        if plot_profiles(prof, labels, "Wet vs dry: torque against mill angle",
                         os.path.join(figdir, "wet_vs_dry_profiles.png")):
            page.figure("wet_vs_dry_profiles.png", "Torque against mill angle, wet and dry "
                        "(torque_by_angle.csv of each case)")
    else:
        outcomes.append((name, "NOT RUN", ""))

    for name, key, xlabel, logx, what in [
            ("pulp-viscosity", "pulp.viscosity_Pa_s", "pulp viscosity (Pa s)", True,
             "Wet mill, pulp viscosity 1 to 1 000 mPa·s at fixed charge: how the pulp damps the "
             "charge and changes the torque and its angular profile."),
            ("pulp-density", "pulp.density_kg_m3", "pulp density (kg/m³)", False,
             "Wet mill, pulp density 1 000 to 2 000 kg/m³ at fixed charge.")]:
        s = studies[name]
        if not study_header(page, name, s, what, studies_dirs):
            outcomes.append((name, "NOT RUN", ""))
            continue
        rows = s["completed"]
        _, x = column(rows, key)
        _, torque = column(rows, "torque_mean_Nm")
        _, power = column(rows, "power_net_W")
        if any(v is not None for v in x):
            fig = name.replace("-", "_") + ".png"
            plot_pulp_sweep(x, torque, power, xlabel, f"{name}: torque and power",
                            os.path.join(figdir, fig), logx)
            page.figure(fig, f"{name}: mean torque and net power against {xlabel}")
        pts = [(a, b) for a, b in zip(x, torque) if a is not None and b is not None]
        errors = [mean_standard_error(s["dir"], r.get("case")) for r in rows]
        for r, e in zip(rows, errors):
            r["torque_mean_se_Nm"] = "" if e is None else repr(e)
        known = [e for e in errors if e is not None]
        spread = ""
        significant = None
        if len(pts) >= 2:
            ys = [b for _, b in pts]
            lo, hi = min(ys), max(ys)
            spread = (f" The means of the cases run differ by {hi - lo:.3g} N m "
                      f"({100.0 * (hi - lo) / abs(lo):.2g} % of the smallest).")
            if len(known) == len(rows):
                # Two means differ significantly when apart by more than twice the standard
                # error of their difference.
                se = max(known)
                significant = (hi - lo) > 2.0 * (2.0 ** 0.5) * se
                spread += (f" The standard error of a mean (batch means over lifter passages, "
                           f"column SE) is at most {se:.2g} N m: the spread is "
                           + ("larger than twice that of a difference, a real change."
                              if significant else
                              "within twice that of a difference, no change shown."))
        _, std = column(rows, "torque_std_Nm")
        spts = [(a, b) for a, b in zip(x, std) if a is not None and b is not None]
        if len(pts) < 3:
            # Two means a fraction of the torque's spread apart are no trend.
            word = f"not judged yet ({len(pts)} of {len(s['rows'])} cases completed)"
            page.add(f"The trend of the mean torque with {key} is {word}.{spread}", "")
        else:
            word = trend_word(pts)
            within = ", all within the statistical error" if significant is False else ""
            page.add(f"The mean torque {word} with {key}{within} (observed; no gate).{spread} "
                     f"The torque's fluctuation (std) {trend_word(spts)} with {key}: "
                     + ", ".join(f"{fmt(b)}" for _, b in sorted(spts)) + " N m.", "")
        outcomes.append((name, "run", f"torque {word}"
                         + (" (within the statistical error)" if significant is False else "")))
        case_table(page, rows, [(key, key), ("torque_mean_Nm", "torque (N m)"),
                                ("torque_mean_se_Nm", "SE (N m)"),
                                ("torque_std_Nm", "torque std (N m)"),
                                ("power_net_W", "P (W)"),
                                ("torque_pulp_share_Nm", "pulp share (N m)"),
                                ("toe_angle_deg", "toe (deg)"),
                                ("shoulder_angle_deg", "shoulder (deg)")])
        labels = {r.get("case", ""): f"{to_number(r.get(key)):g}" if to_number(r.get(key)) is not None
                  else r.get("case", "") for r in rows}
        prof = read_profiles(s["dir"], rows)
        pfig = name.replace("-", "_") + "_profiles.png"
        if plot_profiles(prof, labels, f"{name}: torque against mill angle ({key})",
                         os.path.join(figdir, pfig)):
            page.figure(pfig, f"{name}: torque against mill angle, one line per case")


KNOWN_LIMITS = """\
Known limits, from the project's own documents:

- **Coarse pulp in the quick wet mill.** `cases/sala/wet-quick.toml` resolves the pulp with
  dp = 7.5 mm, 2.7 spacings across a 20 mm ball (docs/performance.md §6), below the 6 spacings the
  pulp–ball coupling needs for buoyancy and floating depth within 3 %
  (`coupling::kMinBallDiameterInSpacings`, docs/theory.md §14, "Resolution": at 2.5–3 spacings
  the buoyancy of a fixed ball is 2–3 % low). Its wet torques and the wet studies built on it are
  trends, not validated values; `cases/sala/wet.toml` runs at 6 spacings but takes about a day on
  2 cores (docs/performance.md §7).
- **Thin lifters in the coarse pulp.** A lifter narrower than twice `pulp.penetration_limit` × dp
  (the 12 mm bars at dp = 7.5 mm are 1.6 dp) holds the pulp only by its boundary particles'
  pressure inside it: in wet-quick 15–25 of 9 953 pulp particles lie inside the lifters at a
  time, a few more than dp/2 deep. The mill's outer radial bound keeps them from leaving the
  mill under a lifter (`pulp_leaked` = 0, docs/theory.md §13).
- **Charge shape at low filling.** With the 12 mm bars at J = 0.20 the outer layer stays occupied
  over the top of the mill (balls carried by the lifters): the charge has no shoulder the
  detector can place, and it now reports none (`shoulder_angle_deg` null, `charge_shape_valid`
  false). The cached dry-filling run at J = 0.20 predates that and carries an angle past +180°
  (−174°; its table here leaves the angles out); the torque and power are unaffected.
- **The lifter profile is an assumption.** The SALA mill's lifters are not published; the dry
  speed acceptance is judged on two assumed heights (dry-speed: 12 × 12 mm bars, dry-speed-6mm:
  6 mm high), and its verdict differs between them: tall bars throw the charge over at high speed,
  where Morrell's model, which has no lifter term, keeps the power rising. Which verdict holds for
  the laboratory mill depends on its lifters; the torque measured at 100 Hz would tell.
- **Power models are calibrations.** Morrell's k = 1.26 lumps what his continuum picture leaves
  out; its uncalibrated charge-motion power P_t and the net power k·P_t differ by 26 %, more than
  the ±15 % band of the dry speed acceptance (docs/theory.md §16.5).
- **Statistics of short runs.** The mean torque of a mill slice over one revolution carries a
  statistical error of a few per cent; the FE-lining test therefore gates on three standard
  errors, and the 2 % agreement asked of the DEM–FEM coupling is shown on the full mill
  (docs/theory.md §12).
- **Coarse SPH in CI.** The SPH verification tests run at coarse resolution in CI;
  `bash scripts/sph_verification_fine.sh` reruns them finer with the same gates, and the settling
  sphere against ten Cate et al.'s measurement (`bash scripts/validate_settling_sphere.sh`) is too
  slow for CI (docs/testing.md). Their results are not in this page unless their
  `millsim verify --out runs/validation/verify/<case>` reports are.
"""


def git_commit(repo):
    try:
        out = subprocess.run(["git", "-C", repo, "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", repo, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return out + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gtest-json", action="append", default=None,
                    help="gtest JSON of the verification binary; may be given several times "
                    "(runs of parts of it), default runs/validation/verification.json")
    ap.add_argument("--gtest-list", default=None,
                    help="output of `verification --gtest_list_tests`: tests in it that no JSON "
                    "holds are listed as not run")
    ap.add_argument("--verify-dir", default="runs/validation/verify")
    ap.add_argument("--studies-dir", action="append", default=None,
                    help="folder of study folders; may be given several times, the first that "
                    "holds a study wins (default runs/studies, then validation/studies)")
    ap.add_argument("--out", default="docs/validation.md")
    ap.add_argument("--repo", default=".")
    ap.add_argument("--command", default="bash scripts/validation_report.sh")
    ap.add_argument("--verification-exit", type=int, default=None,
                    help="exit code of the verification binary's run (when it was run now)")
    ap.add_argument("--verification-note", default="",
                    help="how the gtest JSON was obtained (run now, cached)")
    args = ap.parse_args(argv)
    if not args.gtest_json:
        args.gtest_json = ["runs/validation/verification.json"]
    if not args.studies_dir:
        args.studies_dir = ["runs/studies", "validation/studies"]

    out_dir = os.path.dirname(os.path.abspath(args.out))
    figrel = "validation"
    figdir = os.path.join(out_dir, figrel)
    os.makedirs(figdir, exist_ok=True)
    for old in glob.glob(os.path.join(figdir, "*.png")):
        os.remove(old)  # every figure of the page is made now
    page = Page(figdir, figrel)

    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    page.add("# millsim validation report", "",
             "*Generated, do not edit.* This page and its figures are written by "
             f"`{args.command}` (`tools/validation_report.py`) from the files the runs wrote; "
             "no number in it is typed by hand.", "",
             f"- generated: {now}; git commit {git_commit(args.repo)}; machine: "
             f"{os.cpu_count()} cores (nproc)",
             "- verification: " + ", ".join(f"`{p}`" for p in args.gtest_json)
             + (f" ({args.verification_note})" if args.verification_note else "")
             + (f", exit code {args.verification_exit}" if args.verification_exit is not None
                else ""),
             "- studies: " + ", then ".join(f"`{d}/<name>/study.csv`" for d in args.studies_dir)
             + " (the first that holds a study is used)",
             "- regenerate: `bash scripts/validation_report.sh` (reuses the cached verification "
             "run), `--rerun` to run the verification tests again, `--studies` to run or resume "
             "the mill studies first (docs/testing.md).", "")

    tests = []
    gtest_summary = None
    for path in args.gtest_json:
        if os.path.isfile(path):
            try:
                summary, part = read_gtest(path)
                tests += part
                gtest_summary = summary if len(args.gtest_json) == 1 else None
            except (OSError, ValueError, KeyError) as e:
                page.add(f"**The verification results `{path}` could not be read: {e}.**", "")
        else:
            page.add(f"**No verification results: `{path}` is missing** (the verification "
                     "binary did not run, crashed or was stopped before writing it). Run "
                     "`bash scripts/validation_report.sh --rerun`.", "")
    not_run = []
    if args.gtest_list and os.path.isfile(args.gtest_list):
        have = {f"{t['suite']}.{t['name']}" for t in tests}
        suite = ""
        for line in open(args.gtest_list):
            if not line.strip() or line.startswith("Running main()"):
                continue
            if not line.startswith(" "):
                suite = line.split("#")[0].strip()
            else:
                name = suite + line.split("#")[0].strip()
                if name not in have and ".DISABLED_" not in name and not name.split(".")[-1].startswith("DISABLED_"):
                    not_run.append(name)
    tests += read_verify_reports(args.verify_dir)

    if not_run:
        page.add(f"**{len(not_run)} verification test{'s' if len(not_run) > 1 else ''} did not "
                 "run for this page** (no result in "
                 "the JSON read): " + ", ".join(f"`{n}`" for n in not_run) + ".", "")
    checks = [(t, c) for t in tests for c in t["checks"]]
    n_pass = sum(1 for t in tests if t["passed"])
    n_fail = sum(1 for t in tests if not t["passed"] and not t["skipped"])
    n_skip = sum(1 for t in tests if t["skipped"])
    c_pass = sum(1 for _, c in checks if c.get("passed"))
    c_fail = len(checks) - c_pass

    page.add("## Verification: every system against its reference", "",
             "Each verification test (`tests/verification/`, label `verification`) compares "
             "millsim with an analytic solution, a published set-up or a conservation law, and "
             "records each comparison (tests/support/record_check.hpp). *Reference* is null for "
             "a bound that is not a comparison with a reference (a sanity check); *error* is "
             "relative (%) or absolute (in the unit of the value); a `millsim verify` check's "
             "value is already the deviation it gates.", "")
    if tests:
        page.add(f"**{n_pass} of {len(tests)} tests passed, {n_fail} failed"
                 + (f", {n_skip} skipped" if n_skip else "")
                 + f"; {c_pass} of {len(checks)} recorded checks passed, {c_fail} failed.**", "")
        if gtest_summary is not None and "time" in gtest_summary:
            page.add(f"The verification run took {gtest_summary['time']} "
                     f"({gtest_summary.get('timestamp', '')}).", "")
        page.add("| system | tests | passed | failed | checks | checks failed |",
                 "|---|---|---|---|---|---|")
        for system in SYSTEMS:
            ts = [t for t in tests if t["system"] == system]
            if not ts:
                continue
            cs = [c for t in ts for c in t["checks"]]
            page.add(f"| {system} | {len(ts)} | {sum(1 for t in ts if t['passed'])} | "
                     f"{sum(1 for t in ts if not t['passed'] and not t['skipped'])} | {len(cs)} | "
                     f"{sum(1 for c in cs if not c.get('passed'))} |")
        page.add("")
        if plot_gate_use(tests, os.path.join(figdir, "gate_use.png")):
            page.figure("gate_use.png", "The largest share of its gate that each test uses: "
                        "|error| / tolerance, or value / bound (log scale; 1 = on the gate)")

    for system in SYSTEMS:
        ts = [t for t in tests if t["system"] == system]
        if not ts:
            continue
        page.add(f"### {system}", "")
        page.add("| test | quantity | reference (source) | result | error | gate | pass |",
                 "|---|---|---|---|---|---|---|")
        for t in ts:
            label = f"{t['suite']}.{t['name']}"
            if not t["checks"]:
                state = "skipped" if t["skipped"] else ("pass" if t["passed"] else "**FAIL**")
                page.add(f"| {md_cell(label)} | (no recorded check) | — | — | — | — | {state} |")
                continue
            for c in t["checks"]:
                ref = fmt(c.get("reference"))
                unit = c.get("unit") or ""
                if c.get("reference") is not None and unit:
                    ref += " " + unit
                src = c.get("source") or ""
                refcell = f"{ref} ({src})" if src else ref
                val = fmt(c.get("value")) + (" " + unit if unit else "")
                page.add(f"| {md_cell(label)} | {md_cell(c.get('what', ''))} | {md_cell(refcell)} "
                         f"| {md_cell(val)} | {md_cell(fmt_error(c))} | "
                         f"{md_cell(c.get('gate', ''))} | "
                         f"{'pass' if c.get('passed') else '**FAIL**'} |")
            if not t["passed"] and all(c.get("passed") for c in t["checks"]):
                page.add(f"| {md_cell(label)} | (the test failed outside its recorded checks) | — "
                         "| — | — | — | **FAIL** |")
        page.add("")

    failed = [t for t in tests if not t["passed"] and not t["skipped"]]
    if failed:
        page.add("### Failures", "")
        for t in failed:
            page.add(f"- `{t['suite']}.{t['name']}`:")
            for f in t["failures"][:3]:
                first = [ln for ln in f.splitlines() if ln.strip() and not ln.strip().startswith(
                    ("Value of:", "Actual:", "Expected:"))][:3]
                page.add("  `" + md_cell(" / ".join(first))[:400] + "`")
        page.add("")

    series = [s for t in tests for s in t["series"]]
    if series:
        page.add("### Curves of the verification cases", "",
                 "The curves the `millsim verify` reports carry (`series`), as the tests ran them.",
                 "")
        for i, s in enumerate(series):
            name = f"series_{i:02d}_" + "".join(ch if ch.isalnum() else "_"
                                                for ch in str(s.get("case", i)))[:40] + ".png"
            if plot_series(s, os.path.join(figdir, name)):
                page.figure(name, f"{s.get('case', '')}: {s.get('title', '')}")

    outcomes = []
    studies_section(page, args.studies_dir, outcomes)
    validation_wear.wear_section(page, outcomes)
    validation_periodic.periodic_section(page, outcomes)

    page.add("## What millsim gets right and where it is uncertain", "")
    if tests:
        page.add(f"- {n_pass} of {len(tests)} verification tests and {c_pass} of {len(checks)} "
                 f"recorded checks pass" + (f"; failing: " + ", ".join(
                     f"`{t['suite']}.{t['name']}`" for t in failed) if failed else "") + ".")
        by_system = []
        for system in SYSTEMS:
            ts = [t for t in tests if t["system"] == system]
            if ts:
                skipped = sum(1 for t in ts if t["skipped"])
                by_system.append(f"{system} {sum(1 for t in ts if t['passed'])}/{len(ts)}"
                                 + (f" ({skipped} skipped)" if skipped else ""))
        page.add("- By system (tests passed / run): " + ", ".join(by_system) + ".")
        ranked = sorted(((gate_used(c), t, c) for t, c in checks if gate_used(c) is not None),
                        key=lambda x: -x[0])
        compared = [r for r in ranked if r[2].get("error") is not None]
        bounds = [r for r in ranked if r[2].get("error") is None]
        for title, rows in [("The comparisons with a reference closest to (or beyond) their "
                             "gate, |error| / tolerance:", compared[:6]),
                            ("The bounds (no reference) closest to their limit, value / bound:",
                             bounds[:3])]:
            if not rows:
                continue
            page.add(f"- {title}")
            for u, t, c in rows:
                page.add(f"  - {u:.2f}: {t['system']}, `{t['suite']}.{t['name']}`, "
                         f"{md_cell(c.get('what', ''))} = {fmt(c.get('value'))} "
                         f"{c.get('unit') or ''} ({md_cell(c.get('gate', ''))}; "
                         f"{md_cell(c.get('source', ''))})")
        tight = sum(1 for u, _, _ in ranked if u > 0.5)
        page.add(f"- {tight} of {len(ranked)} checks with a known gate share use more than half "
                 "of their gate; the others pass with a wide margin.")
    else:
        page.add("- No verification results were read: nothing can be said about them.")
    if not_run:
        page.add(f"- {len(not_run)} verification test{'s' if len(not_run) > 1 else ''} did not "
                 "run for this page: "
                 + ", ".join(f"`{n}`" for n in not_run) + "; nothing is claimed for them here.")
    for name, verdict, detail in outcomes:
        page.add(f"- Study `{name}`: {verdict}" + (f" ({detail})" if detail else "") + ".")
    page.add("", KNOWN_LIMITS)

    with open(args.out, "w") as f:
        f.write("\n".join(page.lines).rstrip() + "\n")
    print(f"validation_report: wrote {args.out} and {len(page.figures)} figures in {figdir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

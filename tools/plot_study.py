#!/usr/bin/python3
"""Plots of one millsim study folder: each result against each varied key.

Usage: /usr/bin/python3 tools/plot_study.py STUDY_DIR

Reads study.json (the expanded design written by `millsim sweep`: factors, results, cases) and
study.csv (one row per case: case, status, exit_code, message, each varied key, then the scalars
of the cases' summary.json). Writes plot_<result>.png into STUDY_DIR for every result of
study.json's "results" that at least one completed case has, with one panel per varied key:
  - one-at-a-time design: the key's own cases (the others at their baseline), one line;
  - full design: one line per combination of the other keys' values (for two keys: one line per
    value of the other key).
The mean torque and the net power carry bars of ±1.96 standard errors (95 %) where the cases'
summaries have them (torque_mean_se_Nm, power_net_se_W: batch means over lifter passages).
Values that are not numbers (scenario files of a "base" entry, strings) are plotted as categories.
Failed and unfinished cases are left out. Without matplotlib it prints a warning and exits 0.
"""

import csv
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
except ImportError:
    print("plot_study.py: warning: matplotlib is not installed; no plots (study.csv is written)",
          file=sys.stderr)
    sys.exit(0)


# The standard error that goes with a result, from the same summary.
STANDARD_ERROR = {"torque_mean_Nm": "torque_mean_se_Nm", "power_net_W": "power_net_se_W"}


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def x_values(labels):
    """Numbers where every label is one; otherwise category positions and tick labels."""
    nums = [number(t) for t in labels]
    if all(n is not None for n in nums):
        return nums, None
    cats = list(dict.fromkeys(labels))
    return [float(cats.index(t)) for t in labels], cats


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    folder = sys.argv[1]
    try:
        design = json.load(open(os.path.join(folder, "study.json")))
        rows = list(csv.DictReader(open(os.path.join(folder, "study.csv"), newline="")))
    except (OSError, ValueError) as e:
        print(f"plot_study.py: cannot read the study in {folder}: {e}", file=sys.stderr)
        return 1
    factors = [f["key"] for f in design["factors"]]
    by_id = {r["case"]: r for r in rows}
    cases = [c for c in design["cases"] if by_id.get(c["id"], {}).get("status") == "completed"]
    written = []
    for result in design.get("results", []):
        if not any(number(by_id[c["id"]].get(result)) is not None for c in cases):
            continue
        fig, axes = plt.subplots(1, len(factors), figsize=(5.5 * len(factors), 4.2), squeeze=False)
        for k, key in enumerate(factors):
            ax = axes[0][k]
            # The lines of this panel: cases grouped by the other keys' levels.
            groups = {}
            for c in cases:
                if design["design"] == "one-at-a-time" and c["level"][k] < 0:
                    continue
                other = tuple(c["level"][j] for j in range(len(factors)) if j != k)
                groups.setdefault(other, []).append(c)
            all_labels = [c["values"][key] for g in groups.values() for c in g]
            if not all_labels:
                ax.set_visible(False)
                continue
            _, cats = x_values(all_labels)
            for other, members in groups.items():
                pts = []
                for c in members:
                    y = number(by_id[c["id"]].get(result))
                    if y is None:
                        continue
                    label = c["values"][key]
                    x = float(cats.index(label)) if cats else number(label)
                    se = number(by_id[c["id"]].get(STANDARD_ERROR.get(result, "")))
                    pts.append((x, y, 1.96 * se if se is not None else 0.0))
                if not pts:
                    continue
                pts.sort()
                name = ", ".join(
                    f"{factors[j].split('.')[-1]} = {members[0]['values'][factors[j]]}"
                    for j in range(len(factors))
                    if j != k and design["design"] == "full"
                )
                if any(p[2] > 0.0 for p in pts):
                    ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts],
                                fmt="o-", capsize=3, label=name or None)
                else:
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=name or None)
            if cats:
                ax.set_xticks(range(len(cats)))
                ax.set_xticklabels(cats)
            ax.set_xlabel(key)
            ax.set_ylabel(result)
            ax.grid(True, alpha=0.3)
            if any(ax.get_legend_handles_labels()[1]):
                ax.legend(fontsize="small")
        bars = " (bars: 95 %, ±1.96 standard errors)" if result in STANDARD_ERROR else ""
        fig.suptitle(f"study {design['name']}: {result}{bars}")
        fig.tight_layout()
        path = os.path.join(folder, f"plot_{result}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    print(f"plot_study.py: {len(written)} plot(s) in {folder}"
          + ("" if written else " (no completed case has any of the results)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())

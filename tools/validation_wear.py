"""The liner-wear part of docs/validation.md (tools/validation_report.py): the side-by-side
comparison with LIGGGHTS 3.8 and the SALA liner over its wear cycles, from the cached results in
validation/wear/ (validation/wear/README.md says how each is made)."""
import csv
import json
import math
import os
import shutil

import plot_wear

WEAR_DIR = "validation/wear"
# The gate of the side-by-side wear totals: within 10 % on the shell and on the lifters.
LIGGGHTS_GATE = 0.10


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def liggghts_part(page, folder, outcomes):
    path = os.path.join(folder, "wear_comparison.json")
    page.add("### Side by side with LIGGGHTS 3.8", "")
    if not os.path.exists(path):
        page.add(f"**Not run**: no `{path}`. Run `bench/liggghts/wear_compare.sh` "
                 f"({os.path.join(folder, 'README.md')}).", "")
        return
    j = json.load(open(path))
    page.add("Both codes continue the same settled SALA dry charge for "
             f"{j.get('revolutions', 1):.2f} revolution(s) ({j.get('window_s', 0):.3f} s) with "
             "Finnie wear in the per-step form LIGGGHTS 3.8 computes (millsim "
             "`wear.finnie_form = \"liggghts\"`, docs/theory.md §17) and the same k, millsim "
             "booking a contact on a shared edge on the triangle LIGGGHTS makes it active on "
             "(`--wear-edges-as-liggghts`). The error of a ratio is one standard deviation from "
             "the paired increments of the two codes over tenths of the revolution "
             "(`bench/liggghts/wear_report.py`).", "")
    page.add("| surface | LIGGGHTS 3.8 (m³) | millsim (m³) | millsim / LIGGGHTS | gate | pass |",
             "|---|---|---|---|---|---|")
    stats = j.get("statistics", {})
    failed = []
    for surface, t in j.get("totals_m3", {}).items():
        ratio = j["ratio_millsim_over_liggghts"][surface]
        sigma = stats.get(surface, {}).get("ratio_sigma")
        gated = surface in ("shell", "lifters")
        ok = abs(ratio - 1.0) <= LIGGGHTS_GATE
        if gated and not ok:
            failed.append(surface)
        page.add(f"| {surface} | {t['liggghts']:.4g} | {t['millsim']:.4g} | {ratio:.3f}"
                 + (f" ± {sigma:.3f}" if sigma is not None else "") + " | "
                 + (f"±{100 * LIGGGHTS_GATE:.0f} %" if gated else "— (meshes differ)") + " | "
                 + (("pass" if ok else "**FAIL**") if gated else "—") + " |")
    page.add("")
    for name in sorted(os.listdir(folder)):
        if name.endswith(".png"):
            copy = "wear_liggghts_" + name.removeprefix("wear_")
            shutil.copy(os.path.join(folder, name), os.path.join(page.figdir, copy))
            page.figure(copy, "LIGGGHTS 3.8 and millsim, "
                        + name[:-4].removeprefix("wear_").replace("_", " "))
    outcomes.append(("wear vs LIGGGHTS", "within the gate" if not failed else
                     "outside the gate on " + ", ".join(failed),
                     "shell and lifter wear over one revolution within 10 %"))


def cycles_part(page, folder, outcomes):
    page.add("### The SALA liner over its wear cycles (`cases/sala/wear.toml`)", "")
    cycles_csv = os.path.join(folder, "cycles.csv")
    if not os.path.exists(cycles_csv):
        page.add(f"**Not run**: no `{cycles_csv}` ({os.path.join(folder, 'README.md')}).", "")
        return
    cycles = read_rows(cycles_csv)
    profiles = read_rows(os.path.join(folder, "lifter_profiles.csv"))
    meta = json.load(open(os.path.join(folder, "cycles.json")))
    page.add(f"`{meta['command']}`: the dry SALA mill with Archard wear, each cycle one "
             "revolution after settling; the liner then recedes by the acceleration times the "
             "depth the cycle wore (docs/theory.md §17). Net power with its standard error by "
             "batch means over lifter passages (`power_net_se_W` of cycles.csv).", "")
    page.add("| cycle | liner life (h) | net power (W) | change from cycle 0 | worn volume (m³) "
             "| lifter height, mean (mm) | leading face angle, mean (°) |",
             "|---|---|---|---|---|---|---|")
    powers = []
    for r in cycles:
        k = int(r["cycle"])
        p = float(r["power_net_W"])
        se = float(r["power_net_se_W"]) if r.get("power_net_se_W") else float("nan")
        powers.append((p, se))
        bars = [b for b in profiles if int(b["cycle"]) == k]
        h = sum(float(b["height_m"]) for b in bars) / max(1, len(bars))
        a = sum(float(b["leading_face_angle_deg"]) for b in bars) / max(1, len(bars))
        change = ""
        if k > 0 and p is not None and powers[0][0]:
            d = p - powers[0][0]
            sd = math.hypot(se, powers[0][1])
            change = f"{d:+.2f} W ({d / sd:+.1f} σ)"
        page.add(f"| {k} | {float(r['life_h']):.0f} | "
                 + (f"{p:.2f} ± {se:.2f}" if p is not None else r["power_net_W"])
                 + f" | {change} | {float(r['wear_volume_m3']):.3g} | {1e3 * h:.2f} | "
                 f"{a + 0.0 if abs(a) > 5e-3 else 0.0:.2f} |")
    page.add("")
    last = [b for b in profiles if int(b["cycle"]) == max(int(x["cycle"]) for x in profiles)]
    page.add(f"After the last cycle ({last[0]['life_h'] if last else '?'} h) the bars stand "
             + ", ".join(f"{1e3 * float(b['height_m']):.2f} mm" for b in last)
             + " high with leading faces at "
             + ", ".join(f"{float(b['leading_face_angle_deg']):.1f}°" for b in last)
             + " (lifter_profiles.csv).", "")
    figs = {"wear_profiles.png": "The bars' sections at mid-length over the cycles",
            "wear_power.png": "Net power, lifter height and leading-face angle against liner life",
            "wear_lifter.png": "Worn depth round the lifter's section, first cycle",
            "wear_shell.png": "Worn depth of the shell over the mill angle, first cycle"}
    plot_wear.plot_cycles(folder, os.path.join(page.figdir, "wear_cycle_profiles.png"),
                          os.path.join(page.figdir, "wear_cycle_power.png"))
    rows = plot_wear.read_rows(os.path.join(folder, "cycle_00", "wear_map.csv"))
    plot_wear.plot_lifter(rows, os.path.join(page.figdir, "wear_cycle_lifter.png"))
    plot_wear.plot_shell(rows, os.path.join(page.figdir, "wear_cycle_shell.png"))
    for name, caption in figs.items():
        page.figure(name.replace("wear_", "wear_cycle_"), caption)
    beyond = [k for k, (p, se) in enumerate(powers) if k > 0 and p is not None
              and abs(p - powers[0][0]) > 2 * math.hypot(se, powers[0][1])]
    outcomes.append(("wear cycles", "net power changed beyond two standard errors in cycle(s) "
                     + ", ".join(map(str, beyond)) if beyond else
                     "no change of net power beyond two standard errors",
                     f"{len(cycles)} cycles"))


def wear_section(page, outcomes, wear_dir=WEAR_DIR):
    page.add("## Liner wear", "",
             "The wear laws against their formulas are the `DemWear` tests of the DEM table "
             "above (Archard's volume of a sliding ball, Finnie's volume of one impact over "
             "10–90°, the shell wear at two facet sizes).", "")
    liggghts_part(page, os.path.join(wear_dir, "liggghts"), outcomes)
    cycles_part(page, os.path.join(wear_dir, "sala"), outcomes)

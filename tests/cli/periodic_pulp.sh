#!/usr/bin/env bash
# The pulp on a periodic slice from the command line.
# - At rest (water only, no lifters, the mill standing), the slice is the same along its axis: the
#   pressure next to the seam equals the pressure half way along, and both equal the closed mill's
#   at its mid-plane, which lies beyond a kernel's reach of its end walls.
# - The wet mill (balls and pulp) runs on a slice: no pulp through the shell or inside a ball,
#   every ball and pulp particle inside [0, L) along the axis; on the FE lining too, with the
#   coupled energy balance closed.
# - A slice that is not a whole number of pulp spacings, or shorter than three of the pulp's
#   neighbour cells, is refused naming mill.length_m.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
periodic=(--set mill.axial_boundary=periodic --set mill.end_walls=false)

refused() {
  local case_file="$1" fragment="$2"; shift 2
  "$bin" info "$case_file" "$@" >"$tmp/out" 2>&1
  local rc=$?
  [[ $rc -eq 2 ]] || fail "exit code $rc (expected 2) for: $* ; $(cat "$tmp/out")"
  grep -qF -- "mill.length_m" "$tmp/out" || fail "message does not name mill.length_m: $(cat "$tmp/out")"
  grep -qF -- "$fragment" "$tmp/out" || fail "message lacks '$fragment': $(cat "$tmp/out")"
}
water="$src/cases/sala/water-only.toml"
refused "$water" "whole number of pulp spacings" "${periodic[@]}" --set mill.length_m=0.115
refused "$water" "three pulp neighbour cells" "${periodic[@]}" --set mill.length_m=0.08
refused "$water" "three pulp neighbour cells" "${periodic[@]}" --set pulp.dp_m=0.015 \
  --set mill.length_m=0.15

# Water at rest, dp = 15 mm (coarse, as pulp_run.sh), in an 0.165 m slice (11 spacings) and in
# the closed mill as long: probes 1 mm from the seam (both sides) and half way, a spacing above
# the bottom of the shell.
rest=(--quiet --set pulp.dp_m=0.015 --set mill.length_m=0.165 --set mill.lifters.count=0
      --set drive.fraction_of_critical=0 --set drive.start_time_s=0 --set drive.ramp_time_s=0
      --set analysis.settling_time_s=0.1 --set output.vtk_interval_s=0.1
      --set 'pulp.probe_points_m=[0.0, -0.135, 0.001, 0.0, -0.135, 0.0825, 0.0, -0.135, 0.164]')
"$bin" run "$water" --out "$tmp/slice" "${rest[@]}" "${periodic[@]}" --end-time 0.2 >/dev/null \
  2>"$tmp/err" || fail "water at rest, slice: $(cat "$tmp/err")"
"$bin" run "$water" --out "$tmp/closed" "${rest[@]}" --end-time 0.2 >/dev/null 2>"$tmp/err" ||
  fail "water at rest, closed: $(cat "$tmp/err")"
/usr/bin/python3 - "$tmp/slice" "$tmp/closed" <<'PY' || fail "pressure along the slice at rest"
import csv, json, math, sys
def mean_probes(d):
    rows = list(csv.reader(open(f"{d}/probes.csv")))
    cols = rows[0].index("pm0_pressure_Pa"), rows[0].index("pm1_pressure_Pa"), rows[0].index("pm2_pressure_Pa")
    late = [r for r in rows[1:] if float(r[0]) > 0.1]
    return [sum(float(r[c]) for r in late) / len(late) for c in cols]
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["completed"] and s["pulp_leaked"] == 0, (s["completed"], s["pulp_leaked"])
seam_lo, mid, seam_hi = mean_probes(sys.argv[1])
closed_mid = mean_probes(sys.argv[2])[1]
# The slice has no seam: at rest its pressure field is the same at every z, up to the lattice's
# noise at rest (0.4 % between the two runs here); 1 % is a tenth of a spacing of depth.
for p in (seam_lo, seam_hi):
    assert abs(p / mid - 1) < 0.01, (seam_lo, mid, seam_hi)
assert abs(mid / closed_mid - 1) < 0.01, (mid, closed_mid)
# Hydrostatics: the pool's depth h from its particles (area N dp³ / L of a circular segment of
# the R = 0.15 m shell), the probe dp above the shell: rho g (h - dp). 5 %: the probe samples one
# spacing from the wall of a pool seven spacings deep (the tank verification, finer, holds 1 %).
R, dp, L = 0.15, 0.015, 0.165
area = s["pulp_particles"] * dp**3 / L
lo, hi = 0.0, 2 * math.pi  # the segment's central angle: (θ − sin θ) R² / 2 = area
for _ in range(100):
    th = 0.5 * (lo + hi)
    lo, hi = (th, hi) if (th - math.sin(th)) * R * R / 2 < area else (lo, th)
h = R * (1 - math.cos(th / 2))
expected = 1000.0 * 9.81 * (h - dp)
assert abs(mid / expected - 1) < 0.05, (mid, expected)
print(f"at rest: seam {seam_lo:.1f} / {seam_hi:.1f} Pa, mid-slice {mid:.1f} Pa, closed mill "
      f"{closed_mid:.1f} Pa, rho g (h - dp) {expected:.1f} Pa")
PY

# The wet mill on a 0.09 m slice (12 spacings of 7.5 mm, 4.5 balls), the balls settling for
# 20 ms before the pulp is filled in, then 20 ms of the coupled run turning.
wet="$src/cases/sala/wet-quick.toml"
"$bin" run "$wet" --out "$tmp/wet" --quiet "${periodic[@]}" --set mill.length_m=0.09 \
  --set pulp.charge_settle_time_s=0.02 --set drive.start_time_s=0 --set drive.ramp_time_s=0.002 \
  --set analysis.settling_time_s=0.005 --set output.vtk_interval_s=0.01 \
  --set 'pulp.probe_points_m=[0.1, 0.0, 0.045]' --end-time 0.02 >/dev/null 2>"$tmp/err" ||
  fail "wet slice: $(cat "$tmp/err")"
/usr/bin/python3 - "$tmp/wet" <<'PY' || fail "wet slice outputs"
import glob, json, re, struct, sys
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
assert s["completed"] and s["balls"] > 200 and s["pulp_particles"] > 1000, (s["balls"], s["pulp_particles"])
assert s["pulp_leaked"] == 0 and s["pulp_inside_balls"] == 0, (s["pulp_leaked"], s["pulp_inside_balls"])
assert abs(s["torque_per_length_Nm_per_m"] - s["torque_mean_Nm"] / 0.09) < 1e-9 * abs(s["torque_mean_Nm"])
def z_of(frame):  # the appended raw points of a VTP frame
    b = open(frame, "rb").read()
    n = int(re.search(rb'NumberOfPoints="(\d+)"', b).group(1))
    off = int(re.search(rb'Name="Points" NumberOfComponents="3" format="appended" offset="(\d+)"', b).group(1))
    data = b[b.index(b"_", b.index(b"<AppendedData")) + 1:]
    return struct.unpack_from(f"<{3 * n}d", data, off + 8)[2::3]
for kind in ("balls", "pulp"):
    z = z_of(sorted(glob.glob(f"{d}/vtk/{kind}_*.vtp"))[-1])
    assert all(0.0 <= v < 0.09 for v in z), (kind, min(z), max(z))
PY
# The same wet slice on the FE lining (its two ends tied): the pulp stays inside the lining and
# the balls, and the coupled energy balance closes to its 1 % (wet_run.sh's gate).
"$bin" run "$wet" --out "$tmp/wet_fe" --quiet "${periodic[@]}" --set mill.length_m=0.09 \
  --set 'structure.model="fe"' --set structure.lining_thickness_m=0.01 \
  --set structure.element_size_m=0.03 --set pulp.charge_settle_time_s=0.02 \
  --set drive.start_time_s=0 --set drive.ramp_time_s=0.002 --set analysis.settling_time_s=0.005 \
  --set output.vtk_interval_s=0.01 --set 'pulp.probe_points_m=[0.1, 0.0, 0.045]' \
  --end-time 0.01 >/dev/null 2>"$tmp/err" || fail "wet slice on the FE lining: $(cat "$tmp/err")"
/usr/bin/python3 - "$tmp/wet_fe" <<'PY' || fail "wet slice on the FE lining: outputs"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["completed"] and s["fe_elements"] > 0 and s["pulp_particles"] > 1000
assert s["pulp_leaked"] == 0 and s["pulp_inside_balls"] == 0, (s["pulp_leaked"], s["pulp_inside_balls"])
assert abs(s["energy_balance_error"]) < 0.01, s["energy_balance_error"]
PY
echo "periodic_pulp: ok"

#!/usr/bin/env bash
# Each kind of instability, provoked by a scenario, stops the run with exit code 3 and a message
# that names the cause, the ball, the time and the parameter to change; no summary.json is left
# that could pass for a result. (A non-finite state cannot be reached from a valid scenario, since
# the checks below stop a run first: tests/unit/dem/instability_test.cpp injects one.)
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
case="$src/cases/sala/dry.toml"
base=(--quiet --end-time 1 --set charge.filling_fraction=0.05 --set drive.start_time_s=0
      --set drive.ramp_time_s=0 --set analysis.settling_time_s=0 --set output.vtk_interval_s=0)

expect_instability() {  # name, message fragments..., then -- and the extra arguments
  run_and_check "$case" base "$@"
}

run_and_check() {  # scenario, name of its base-argument array, then as expect_instability
  local scenario="$1"
  local -n base_args="$2"
  shift 2
  local name="$1"; shift
  local fragments=()
  while [[ "$1" != "--" ]]; do fragments+=("$1"); shift; done
  shift
  "$bin" run "$scenario" --out "$tmp/$name" "${base_args[@]}" "$@" > /dev/null 2> "$tmp/$name.err"
  check_instability "$name" $? "${fragments[@]}"
}

check_instability() {  # name, exit code, message fragments... (the run wrote $tmp/$name.err)
  local name="$1" rc="$2"; shift 2
  local fragments=("$@")
  [[ $rc -eq 3 ]] || fail "$name: exit code $rc (expected 3): $(cat "$tmp/$name.err")"
  for f in "${fragments[@]}"; do
    grep -qF -- "$f" "$tmp/$name.err" || fail "$name: message lacks '$f': $(cat "$tmp/$name.err")"
  done
  # The modules name parameters in their own terms ({dem.dt_fraction}): the run names scenario keys.
  ! grep -qE '\{(dem|sph|fem)\.' "$tmp/$name.err" ||
    fail "$name: names a module's parameter, not its scenario key: $(cat "$tmp/$name.err")"
  [[ ! -e "$tmp/$name/summary.json" ]] || fail "$name: a summary.json was written"
  echo "$name: $(cut -c1-150 "$tmp/$name.err")"
}

# The time step was chosen for impacts at 0.01 m/s (the lowest speed accepted; set-up accepts the
# step for that speed), but the balls hit at metres per second: their contacts are stiffer.
expect_instability step "time step beyond the stability limit" "at t = " "ball " \
  "contact.reference_speed_m_s" -- --set contact.reference_speed_m_s=0.01 --set contact.dt_fraction=0.1

# Balls of a soft rubber (E = 100 kPa) sink into each other.
expect_instability overlap "overlap beyond the safe fraction" "at t = " "ball " \
  "contact.max_overlap_fraction" "youngs_modulus_Pa" -- \
  --set balls.youngs_modulus_Pa=1e5 --set mill.material.youngs_modulus_Pa=1e5

# A liner with a hole at the bottom: the charge falls out through the shell.
"$bin" geometry "$case" --out "$tmp/stl" > /dev/null || fail "geometry export"
/usr/bin/python3 - "$tmp/stl" "$tmp/holed.stl" <<'PY' || fail "making the holed liner"
import math, struct, sys, os
tris = []
for name in ["shell", "lifters"]:
    data = open(os.path.join(sys.argv[1], name + ".stl"), "rb").read()
    n = struct.unpack_from("<I", data, 80)[0]
    for i in range(n):
        v = struct.unpack_from("<12f", data, 84 + 50 * i)
        t = [v[3:6], v[6:9], v[9:12]]
        cx, cy = sum(p[0] for p in t) / 3, sum(p[1] for p in t) / 3
        if abs(math.degrees(math.atan2(cy, cx)) + 90.0) > 25.0:  # drop 50° around the bottom
            tris.append(t)
with open(sys.argv[2], "w") as f:
    f.write("solid holed\n")
    for t in tris:
        f.write(" facet normal 0 0 0\n  outer loop\n")
        for p in t:
            f.write("   vertex %.9g %.9g %.9g\n" % p)
        f.write("  endloop\n endfacet\n")
    f.write("endsolid holed\n")
PY
expect_instability leak "ball left the mill" "through the shell" "at t = " "mill.liner_stl" -- \
  --set "mill.liner_stl=$tmp/holed.stl"

# The pulp: water alone in the mill (cases/sala/water-only.toml), from rest, the drive at once.
water="$src/cases/sala/water-only.toml"
wbase=(--quiet --end-time 0.5 --set drive.start_time_s=0 --set drive.ramp_time_s=0
       --set analysis.settling_time_s=0 --set output.vtk_interval_s=0)
expect_pulp() {  # as expect_instability, on the water-only mill
  run_and_check "$water" wbase "$@"
}

# A speed of sound of 0.5 m/s (the default is 10 x the flow speed, 26 m/s): the Tait pressure of
# a 2 % compression is 0.7 Pa, so the water's weight (1 kPa at the bottom) squeezes it far beyond
# the 10 % a weakly compressible fluid may deviate.
expect_pulp pulp-density "pulp particle" "has density" "pulp.speed_of_sound_m_s" "at step" -- \
  --set pulp.speed_of_sound_m_s=0.5

# The shell and end walls hold the pulp within 3 dp instead of 0.45 dp, and a speed of sound of
# 1.5 m/s (density variation allowed up to 100 %) lets the water's weight push it through the shell
# (at 0.04 s).
expect_pulp pulp-leak "pulp left the mill" "passed through the shell" "at t = " \
  "pulp.boundary_penetration_limit" "pulp.max_leaked_fraction" -- \
  --set pulp.speed_of_sound_m_s=1.5 --set pulp.max_density_variation=1 \
  --set pulp.boundary_penetration_limit=3
# The same with up to half the pulp allowed through: the run completes, reports the count in
# pulp_leaked and warns.
"$bin" run "$water" --out "$tmp/pulp-leak-allowed" --quiet "${wbase[@]:3}" --end-time 0.06 \
  --set pulp.speed_of_sound_m_s=1.5 --set pulp.max_density_variation=1 \
  --set pulp.boundary_penetration_limit=3 --set pulp.max_leaked_fraction=0.5 \
  > /dev/null 2> "$tmp/pulp-leak-allowed.err" || fail "pulp-leak-allowed: $(cat "$tmp/pulp-leak-allowed.err")"
grep -q "pulp particles ended behind the mill's walls" "$tmp/pulp-leak-allowed.err" ||
  fail "pulp-leak-allowed: no warning: $(cat "$tmp/pulp-leak-allowed.err")"
/usr/bin/python3 -c 'import json,sys; n=json.load(open(sys.argv[1]))["pulp_leaked"]; sys.exit(0 if n > 0 else 1)' \
  "$tmp/pulp-leak-allowed/summary.json" || fail "pulp-leak-allowed: pulp_leaked is 0"
echo "pulp-leak-allowed: $(cut -c1-120 "$tmp/pulp-leak-allowed.err")"

# Balls on the FE lining (cases/sala/dry-elastic.toml): balls of a soft rubber sink into it. The
# lining is made 100 times softer than steel (E = 2 GPa) for a 10 times longer structure step, so
# that the test runs in a second; the overlap is the balls'. (The
# structure's own checks, an inverted element and a non-finite node, are provoked in
# tests/unit/fem/system_test.cpp.)
"$bin" run "$src/cases/sala/dry-elastic.toml" --out "$tmp/fe-overlap" --quiet "${base[@]:3}" \
  --end-time 0.3 --set balls.youngs_modulus_Pa=1e5 --set structure.lining.youngs_modulus_Pa=2e9 \
  --set structure.lifters.youngs_modulus_Pa=2e9 > /dev/null 2> "$tmp/fe-overlap.err"
check_instability fe-overlap $? "overlap beyond the safe fraction" "the FE structure surface" \
  "at t = " "ball " "contact.max_overlap_fraction"
echo "instability: each kind stops the run with its own message and exit code 3"

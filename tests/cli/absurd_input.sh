#!/usr/bin/env bash
# Absurd but well-typed input: refused before anything is allocated or run, with exit code 2, a
# message naming the key, and no output folder (src/millsim/sim/limits.cpp, docs/theory.md §10).
set -u
bin="$1"; src="$2"
case_file="$src/cases/sala/dry.toml"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
n=0

# refused KEY FRAGMENT --set... : `run` exits 2 within seconds, names KEY and FRAGMENT, writes nothing.
refused() {
  local key="$1" fragment="$2"; shift 2
  n=$((n + 1))
  local out="$tmp/run$n" sets=()
  for kv in "$@"; do sets+=(--set "$kv"); done
  timeout 60 "$bin" run "$case_file" --quiet --out "$out" "${sets[@]}" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  [[ $rc -eq 2 ]] || fail "exit code $rc (expected 2) for: $* ; stderr: $(cat "$tmp/err")"
  grep -qF -- "$key" "$tmp/err" || fail "message does not name $key for: $* ; $(cat "$tmp/err")"
  grep -qF -- "$fragment" "$tmp/err" || fail "message lacks '$fragment' for: $* ; $(cat "$tmp/err")"
  [[ $(wc -l < "$tmp/err") -eq 1 ]] || fail "more than one line for: $* ; $(cat "$tmp/err")"
  [[ ! -e "$out" ]] || fail "an output folder was written for: $*"
}

# ~10^9 balls and more: tiny balls at normal filling, a huge mill; the count, the memory it needs.
refused charge.filling_fraction "1.094e+10 balls" charge.diameter_m=0.0001
refused charge.filling_fraction "e+25 balls" charge.diameter_m=1e-9
refused charge.filling_fraction "6.75e+08 balls" mill.inner_diameter_m=20 mill.length_m=50
refused charge.filling_fraction "TiB of memory" mill.inner_diameter_m=20 mill.length_m=50 \
  charge.max_balls=100000000
refused charge.max_balls "[1, 1e+08]" charge.max_balls=1000000000
refused charge.counts "[2000000, 10]" 'charge.size_distribution="list"' \
  'charge.sizes_m=[0.001, 0.002]' 'charge.counts=[2000000, 10]'
# Few balls, but too small for the contact search grids of the mill.
refused charge.diameter_m "balls of at least" charge.diameter_m=0.002 charge.filling_fraction=0.001
refused charge.diameter_m "20 m × 50 m" mill.inner_diameter_m=20 mill.length_m=50 \
  charge.filling_fraction=0.0001
# Torque samples kept in memory beyond any machine.
refused analysis.sample_rate_hz "torque samples" run.end_time_s=1e5 analysis.sample_rate_hz=1e5
# A charge that cannot be placed: beyond the close-packed layers with 5 % gaps, and beyond the
# densest packing of spheres inside 30 mm lifters.
refused charge.filling_fraction "close-packed layers" charge.filling_fraction=0.6 \
  charge.bed_porosity=0.2
refused charge.filling_fraction "densest packing" charge.filling_fraction=0.6 \
  charge.bed_porosity=0.2 mill.lifters.height_m=0.03 mill.lifters.width_m=0.03
# Zero, negative and near-zero material constants.
for v in 0 -7800 1e-300; do refused balls.density_kg_m3 "[1, 100000]" balls.density_kg_m3=$v; done
refused mill.material.density_kg_m3 "[1, 100000]" mill.material.density_kg_m3=0
for v in 0 -1 1e-300; do refused balls.youngs_modulus_Pa "[10000," balls.youngs_modulus_Pa=$v; done
refused mill.material.youngs_modulus_Pa "[10000," mill.material.youngs_modulus_Pa=0
refused balls.poisson_ratio "(-1, 0.5)" balls.poisson_ratio=0.5
# Negative spacing, non-positive sizes.
refused charge.placement_gap "[0, 1]" charge.placement_gap=-0.1
refused charge.diameter_m "(0, 10]" charge.diameter_m=0
refused mill.inner_diameter_m "[0.02, 20]" mill.inner_diameter_m=-0.3
# Lifters taller than the radius, wider than the shell's chord, overlapping round the shell.
refused mill.lifters.height_m "half the mill radius" mill.lifters.height_m=0.2
refused mill.lifters.height_m "half the mill radius" mill.lifters.height_m=10
refused mill.lifters.width_m "chord" mill.lifters.count=1 mill.lifters.width_m=0.2
refused mill.lifters.count "overlap" mill.lifters.count=720
refused mill.lifters.count "overlap" mill.lifters.count=10 mill.lifters.width_m=0.1
# A ball larger than the mill.
refused charge.diameter_m "free radius" charge.diameter_m=0.5
refused charge.diameter_m "free radius" charge.diameter_m=10
# Facets: the angle is bounded, so the shell has at most 3 600 facets.
refused mill.facet_angle_deg "[0.1, 10]" mill.facet_angle_deg=0.001
# Time step: beyond the stability limit, too many steps, longer than a torque sample.
refused contact.dt_fraction "[0.001, 0.2]" contact.dt_fraction=0.5
refused contact.dt_fraction "unstable" contact.dt_fraction=0.2
refused contact.dt_fraction "restitutions 0.02" contact.ball_ball.restitution=0.02
refused contact.dt_s "run.max_steps" contact.dt_s=1e-300
refused contact.dt_s "run.max_steps = 1000" contact.dt_s=1e-6 run.max_steps=1000
refused contact.dt_s "sampling interval" contact.dt_s=0.5
refused contact.reference_speed_m_s "[0.01, 1000]" contact.reference_speed_m_s=1e-300

# Checks made once the contact time is known (Simulation, via check_time_step).
refused contact.dt_s "steps per contact" contact.dt_s=3e-5
refused run.end_time_s "steps" run.end_time_s=1e6
refused contact.dt_fraction "sampling interval" 'contact.normal_law="linear"' \
  contact.linear_stiffness_N_m=1e-3

# The default scenario itself is not refused.
"$bin" info "$case_file" >/dev/null 2>"$tmp/err" || fail "the default scenario is refused: $(cat "$tmp/err")"
echo "absurd input: $n cases refused with exit code 2, a message naming the key, nothing written"

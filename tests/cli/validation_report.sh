#!/usr/bin/env bash
# The validation report (tools/validation_report.py): from a synthetic gtest JSON and synthetic
# study.csv files it writes the page with a table row per recorded check, the acceptance of the
# dry speed sweep computed right for an in-band (PASS) and an out-of-band (FAIL) sweep, a study
# found in the second of two studies folders, a "not run" study with its command, the lifter
# study beside the dry-speed case whose height its scenario.toml gives, and the
# figures; scripts/cache_studies.sh copies a study's results and nothing else. Where the
# verification binary was built, two of its fast tests run with --gtest_output=json and every
# recorded check must be valid JSON with the fields the report reads
# (tests/support/record_check.hpp).
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
tool="$src/tools/validation_report.py"

/usr/bin/python3 - "$tmp" <<'PY' || fail "writing the synthetic inputs"
import json, os, sys
tmp = sys.argv[1]
def check(what, value, ref, err, passed, gate="within 2 %", used=0.5):
    # As gtest 1.12 writes a non-ASCII property: each UTF-8 byte as a code point.
    s = json.dumps({"what": what, "value": value, "reference": ref, "unit": "N",
                    "error": err, "error_kind": "relative", "limit": 0.02, "gate": gate,
                    "gate_used": used, "passed": passed, "source": "Hertz ± theory"},
                   ensure_ascii=False)
    return s.encode("utf-8").decode("latin-1")
suites = [
    {"name": "ChungOoiTest1", "testsuite": [
        {"name": "Elastic", "status": "RUN", "result": "COMPLETED", "time": "0.1s",
         "check_1": check("glass: peak force F_max", 10.7e3, 10.7e3, 1e-4, True),
         "check_2": check("glass: contact time t_c", 40.3e-6, 40.3e-6, 2e-4, True)}]},
    {"name": "MillTorque", "testsuite": [
        {"name": "Theorem", "status": "RUN", "result": "COMPLETED", "time": "1s",
         "failures": [{"failure": "record_check.hpp:52\nValue of: passed\nsynthetic failure",
                       "type": ""}],
         "check_1": check("drive torque impulse", 1.5, 1.0, 0.5, False, used=25.0)}]},
    {"name": "SphDem", "testsuite": [
        {"name": "Buoyancy", "status": "RUN", "result": "COMPLETED", "time": "1s",
         "check_1": check("sph-dem-buoyancy.toml: F / (rho g V) - 1", 0.003, None, 0.003, True),
         "series": json.dumps({"case": "sph-dem-buoyancy.toml", "title": "buoyancy",
                               "series": {"t_s": [0, 1, 2], "force_N": [1.0, 1.1, 1.0]}})}]},
]
json.dump({"tests": 3, "failures": 1, "time": "2s", "testsuites": suites},
          open(os.path.join(tmp, "gtest.json"), "w"))
morrell = {0.5: 88.9, 0.6: 113.5, 0.7: 138.6, 0.75: 151.0, 0.8: 162.8, 0.9: 180.3}
def study(folder, factor):
    os.makedirs(os.path.join(folder, "dry-speed", "cases", "000-fraction_of_critical=0.5"))
    with open(os.path.join(folder, "dry-speed", "study.csv"), "w") as f:
        f.write("case,status,exit_code,message,drive.fraction_of_critical,power_net_W,"
                "power_model_morrell_W,torque_mean_Nm\n")
        for i, (phi, m) in enumerate(morrell.items()):
            f.write(f"{i:03d}-fraction_of_critical={phi},completed,0,,{phi},"
                    f"{factor.get(phi, 0.95) * m},{m},{20 + i}\n")
        f.write("006-fraction_of_critical=0.95,failed,3,\"unstable\nball 12\",0.95,,,\n")
    with open(os.path.join(folder, "dry-speed", "cases", "000-fraction_of_critical=0.5",
                           "torque_by_angle.csv"), "w") as f:
        f.write("angle_deg,torque_Nm,samples\n")
        for k in range(180):
            f.write(f"{2 * k + 1},{20 + k % 7},{10}\n")
study(os.path.join(tmp, "in_band"), {})
# The lifter study: two 6 mm cases; the 12 mm height of dry-speed's phi = 0.5 case comes from its
# resolved scenario.toml (dry-speed does not vary the key), the other dry-speed cases have none.
with open(os.path.join(tmp, "in_band", "dry-speed", "cases", "000-fraction_of_critical=0.5",
                       "scenario.toml"), "w") as f:
    f.write("mill.lifters.count = 4\nmill.lifters.height_m = 0.012\n")
os.makedirs(os.path.join(tmp, "in_band", "dry-lifter-height"))
with open(os.path.join(tmp, "in_band", "dry-lifter-height", "study.csv"), "w") as f:
    f.write("case,status,mill.lifters.height_m,drive.fraction_of_critical,power_net_W,"
            "power_model_morrell_W\n"
            "000,completed,0.006,0.75,130,151\n001,completed,0.006,0.9,117,180.3\n")
study(os.path.join(tmp, "out_of_band"), {0.7: 1.25})
study(os.path.join(tmp, "falling"), {0.8: 1.14, 0.9: 0.86})  # in the band, but falls at 80-90 %
PY

run_tool() {  # studies folder, output page; an empty studies folder first (the lookup falls through)
  /usr/bin/python3 "$tool" --gtest-json "$tmp/gtest.json" --verify-dir "$tmp/none" \
    --studies-dir "$tmp/empty" --studies-dir "$1" --out "$2" --repo "$src" >"$tmp/log" 2>&1 ||
    fail "the tool failed: $(cat "$tmp/log")"
}
mkdir -p "$tmp/a" "$tmp/b" "$tmp/empty"
run_tool "$tmp/in_band" "$tmp/a/validation.md"
run_tool "$tmp/out_of_band" "$tmp/b/validation.md"
page="$tmp/a/validation.md"
grep -q '^| ChungOoiTest1.Elastic | glass: peak force F_max | 1.07e+04 N (Hertz ± theory) | 1.07e+04 N | +0.01 % | within 2 % | pass |$' "$page" ||
  fail "no table row for the peak force: $(grep ChungOoi "$page")"
grep -q '^| MillTorque.Theorem | drive torque impulse | .* | \*\*FAIL\*\* |$' "$page" ||
  fail "no failing row for the torque theorem"
grep -q '2 of 3 tests passed, 1 failed; 3 of 4 recorded checks passed, 1 failed' "$page" ||
  fail "wrong counts: $(grep 'tests passed' "$page")"
grep -q '^\*\*Acceptance: PASS\*\*$' "$page" || fail "in-band sweep not PASS: $(grep -A3 Acceptance "$page")"
grep -q '^\*\*Acceptance: FAIL\*\*$' "$tmp/b/validation.md" ||
  fail "out-of-band sweep not FAIL: $(grep -A3 Acceptance "$tmp/b/validation.md")"
mkdir -p "$tmp/c"
run_tool "$tmp/falling" "$tmp/c/validation.md"
grep -q '^\*\*Acceptance: FAIL\*\*$' "$tmp/c/validation.md" ||
  fail "a sweep that falls at 80-90 % is not FAIL: $(grep -A3 Acceptance "$tmp/c/validation.md")"
grep -q '^- band: 6 of 6 cases within' "$tmp/c/validation.md" || fail "the falling sweep is not in the band"
grep -q 'of the low-speed slope: falls)' "$tmp/c/validation.md" || fail "the fall is not named"
grep -q 'of the low-speed slope: flattens)' "$page" || fail "the in-band sweep does not flatten"
grep -q '| 0.7 | 173.2 | 138.6 | +25.0 % | no |' "$tmp/b/validation.md" ||
  fail "the out-of-band case is not shown with its deviation"
grep -q 'failed case `006-fraction_of_critical=0.95` (exit code 3)' "$page" || fail "failed case hidden"
grep -qF "From \`$tmp/in_band/dry-speed/study.csv\`: 7 cases" "$page" ||
  fail "the dry-speed study not read from the second studies folder: $(grep -A2 '### dry-speed' "$page")"
grep -qF "**Not run**: no \`$tmp/empty/pulp-viscosity/study.csv\` or \`$tmp/in_band/pulp-viscosity/study.csv\`. Run it with \`build/release/millsim sweep cases/studies/pulp-viscosity.toml" "$page" ||
  fail "the pulp viscosity study is not marked not run: $(grep -A3 '### pulp-viscosity' "$page")"
grep -q '^| 12 | 0.5 | 84.45 | 88.9 | -5.0 % | 20 | — | — | dry-speed |$' "$page" ||
  fail "the 12 mm case (height from scenario.toml) missing: $(grep -A12 '### dry-lifter-height' "$page")"
[[ $(grep -c '^| 12 | ' "$page") == 1 ]] || fail "dry-speed cases without a height were shown"
grep -q '^| 6 | 0.9 | 117 | 180.3 | -35.1 % | — | — | — | dry-lifter-height |$' "$page" ||
  fail "no 6 mm row at 0.9: $(grep -A14 '### dry-lifter-height' "$page")"
grep -qF -- '- 6 mm: of the cases run, the power is largest at φ = 0.75 (130 W); P(0.90) / P(0.75) = 0.900' "$page" ||
  fail "the 6 mm peak is not named: $(grep -- '- 6 mm' "$page")"
for png in gate_use.png dry_speed_power.png dry_lifter_height_power.png series_00_sph_dem_buoyancy_toml.png; do
  [[ -s "$tmp/a/validation/$png" ]] || fail "missing figure $png: $(ls "$tmp/a/validation")"
  grep -q "](validation/$png)" "$page" || fail "$png not referenced from the page"
done

# The statistical error of a mean torque: batch means over lifter passages (90° with 4 lifters) of
# the samples after the settling time. Batches alternating between 10 and 12 N m (8 of them, the
# angle wrapping at 360°): SE = std(batch means) / sqrt(8) = 1.0690 / 2.828 = 0.37796 N m.
mkdir -p "$tmp/se/s/cases/c"
printf 'analysis.settling_time_s = 0.5\nmill.lifters.count = 4\n' >"$tmp/se/s/cases/c/scenario.toml"
/usr/bin/python3 - "$tool" "$tmp/se/s" <<'PY' || fail "the standard error of a mean torque"
import importlib.util, sys
spec = importlib.util.spec_from_file_location("report", sys.argv[1])
report = importlib.util.module_from_spec(spec)
spec.loader.exec_module(report)
with open(sys.argv[2] + "/cases/c/torque.csv", "w") as f:
    f.write("time_s,angle_deg,torque_Nm\n")
    f.write("0.1,0,99\n0.2,10,99\n")  # before the settling time: left out
    t, a = 0.6, 0.0
    for batch in range(9):  # the ninth is left open: not counted
        for k in range(9):
            f.write(f"{t:.3f},{a % 360.0:.1f},{10.0 if batch % 2 == 0 else 12.0}\n")
            t += 0.01
            a += 10.0
se = report.mean_standard_error(sys.argv[2], "c")
assert se is not None and abs(se - 0.377964) < 1e-5, se
PY

# The study cache (scripts/cache_studies.sh): the results only, no checkpoints; replaced whole.
c="$tmp/cache_from/dry-speed/cases/000-fraction_of_critical=0.5"
mkdir -p "$c"
cp "$tmp/in_band/dry-speed/study.csv" "$tmp/cache_from/dry-speed/"
echo '{"completed": true}' >"$c/summary.json"; echo 'x' >"$c/checkpoint.bin"; echo 'x' >"$c/torque.csv"
echo 'x' >"$c/energy.csv"
echo '{"id": "000"}' >"$c/case.json"
cp "$tmp/in_band/dry-speed/cases/000-fraction_of_critical=0.5/torque_by_angle.csv" "$c/"
u="$tmp/cache_from/dry-speed/cases/001-fraction_of_critical=0.6"  # cut short: not restored
mkdir -p "$u" && echo '{"completed": false}' >"$u/summary.json" && echo '{}' >"$u/case.json"
mkdir -p "$tmp/cache/dry-speed/cases/stale"
bash "$src/scripts/cache_studies.sh" "$tmp/cache_from" "$tmp/cache" >"$tmp/cache.log" 2>&1 ||
  fail "cache_studies.sh failed: $(cat "$tmp/cache.log")"
got=$(cd "$tmp/cache" && find . -type f | sort | tr '\n' ' ')
want="./dry-speed/cases/000-fraction_of_critical=0.5/case.json ./dry-speed/cases/000-fraction_of_critical=0.5/summary.json ./dry-speed/cases/000-fraction_of_critical=0.5/torque.csv ./dry-speed/cases/000-fraction_of_critical=0.5/torque_by_angle.csv ./dry-speed/cases/001-fraction_of_critical=0.6/case.json ./dry-speed/cases/001-fraction_of_critical=0.6/summary.json ./dry-speed/study.csv "
[[ $got == "$want" ]] || fail "cache holds '$got', expected '$want'"
[[ ! -e $tmp/cache/dry-speed/cases/stale ]] || fail "the old cache was not replaced"
# --restore: the completed case goes back (for the sweep to skip it), the unfinished one does not.
bash "$src/scripts/cache_studies.sh" --restore "$tmp/restored" "$tmp/cache" >"$tmp/cache.log" 2>&1 ||
  fail "cache_studies.sh --restore failed: $(cat "$tmp/cache.log")"
got=$(cd "$tmp/restored" && find . -type f | sort | tr '\n' ' ')
want="./dry-speed/cases/000-fraction_of_critical=0.5/case.json ./dry-speed/cases/000-fraction_of_critical=0.5/summary.json ./dry-speed/cases/000-fraction_of_critical=0.5/torque.csv ./dry-speed/cases/000-fraction_of_critical=0.5/torque_by_angle.csv "
[[ $got == "$want" ]] || fail "restored '$got', expected '$want'"
grep -q "1 completed case(s) restored" "$tmp/cache.log" || fail "no count: $(cat "$tmp/cache.log")"
bash "$src/scripts/cache_studies.sh" "$tmp/none" "$tmp/cache" >"$tmp/cache.log" 2>&1 &&
  fail "cache_studies.sh accepted a missing folder"
grep -q "no folder $tmp/none" "$tmp/cache.log" || fail "no clear error: $(cat "$tmp/cache.log")"

# The record helper's JSON, from the real verification binary where it was built.
verification="$(dirname "$bin")/tests/verification"
if [[ -x "$verification" ]]; then
  OMP_WAIT_POLICY=passive "$verification" --gtest_filter='ChungOoiTest1.*:FemRubber.BlatzKo*' \
    --gtest_output=json:"$tmp/real.json" >"$tmp/real.log" 2>&1 ||
    fail "verification tests failed: $(tail -20 "$tmp/real.log")"
  /usr/bin/python3 - "$tmp/real.json" "$tool" <<'PY' || fail "recorded checks are not valid"
import importlib.util, sys
spec = importlib.util.spec_from_file_location("vr", sys.argv[2])
vr = importlib.util.module_from_spec(spec); spec.loader.exec_module(vr)
_, tests = vr.read_gtest(sys.argv[1])
checks = [c for t in tests for c in t["checks"]]
assert len(tests) == 2 and len(checks) >= 10, (len(tests), len(checks))
keys = {"what", "value", "reference", "unit", "error", "gate", "passed", "source"}
for c in checks:
    assert keys <= set(c), c
    assert c["passed"] is True and isinstance(c["value"], float) and c["gate"] and c["source"], c
assert any("±" in c["gate"] for c in checks), "the ± of an absolute gate did not survive"
PY
else
  echo "note: $verification not built; the recorded-check part is skipped"
fi
echo "validation report: ok"

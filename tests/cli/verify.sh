#!/usr/bin/env bash
# `millsim verify`: a verification scenario runs, prints its checks and passes (exit 0) with a
# complete verification.json; a bad verification key is refused with exit code 2; a scenario file
# is not a verification file.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

OMP_WAIT_POLICY=passive "$bin" verify "$src/cases/verification/sph-poiseuille.toml" --threads 1 \
  --out "$tmp/v" >"$tmp/out" 2>"$tmp/err"
rc=$?
[[ $rc -eq 0 ]] || fail "exit code $rc for the Poiseuille case: $(cat "$tmp/out" "$tmp/err")"
grep -q '^PASSED' "$tmp/out" || fail "no PASSED line: $(cat "$tmp/out")"
[[ $(grep -c '^\[pass\]' "$tmp/out") -ge 10 ]] || fail "fewer checks than expected: $(cat "$tmp/out")"
/usr/bin/python3 - "$tmp/v/verification.json" <<'PY' || fail "verification.json incomplete"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["passed"] is True and len(j["checks"]) >= 10 and j["series"]["t_s"], j
PY

"$bin" verify "$src/cases/verification/sph-poiseuille.toml" --set verification.refine=0 \
  >"$tmp/out" 2>"$tmp/err"
rc=$?
[[ $rc -eq 2 ]] || fail "exit code $rc for refine = 0 (expected 2)"
grep -qF 'verification.refine' "$tmp/err" || fail "message lacks the key: $(cat "$tmp/err")"
"$bin" verify "$src/cases/sala/dry.toml" >"$tmp/out" 2>"$tmp/err"
rc=$?
[[ $rc -eq 2 ]] || fail "exit code $rc for a mill scenario given to verify (expected 2)"
printf '[verification]\nrefine = 1\n' > "$tmp/nocase.toml"
"$bin" verify "$tmp/nocase.toml" >"$tmp/out" 2>"$tmp/err"
rc=$?
[[ $rc -eq 2 ]] || fail "exit code $rc without verification.case (expected 2)"
grep -qF 'verification.case' "$tmp/err" || fail "message lacks the key: $(cat "$tmp/err")"
echo "verify: Poiseuille passes with its checks and JSON; bad verification input refused"

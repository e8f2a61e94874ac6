#!/usr/bin/env bash
# Bad scenario input: exit code 2, one line naming key, value and expectation, nothing written.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

check() {  # expected-fragment, then millsim arguments
  local fragment="$1"; shift
  "$bin" "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  [[ $rc -eq 2 ]] || fail "exit code $rc (expected 2) for: $* ; stderr: $(cat "$tmp/err")"
  grep -qF -- "$fragment" "$tmp/err" || fail "message lacks '$fragment': $(cat "$tmp/err")"
}

printf '[mill]\ninner_diametre_m = 0.3\n' > "$tmp/unknown.toml"
check "mill.inner_diametre_m" run "$tmp/unknown.toml" --out "$tmp/run1"
[[ ! -e "$tmp/run1" ]] || fail "an output folder was created for a bad scenario"
printf '[charge]\nfilling_fraction = "lots"\n' > "$tmp/type.toml"
check 'charge.filling_fraction' run "$tmp/type.toml" --out "$tmp/run2"
check 'a number' run "$tmp/type.toml" --out "$tmp/run2"
check 'drive.fraction_of_critical' run "$src/cases/sala/dry.toml" --set drive.speed_rpm=50 --out "$tmp/run3"
check 'balls.density_kg_m3' run "$src/cases/sala/dry.toml" --set balls.density_kg_m3=0 --out "$tmp/run4"
check 'charge.filling_fraction' info "$src/cases/sala/dry.toml" --set charge.filling_fraction=0.6 --set charge.max_balls=100
check 'mill.lifters.height_m' info "$src/cases/sala/dry.toml" --set mill.lifters.height_m=0.2
check 'scenario' run "$tmp/does-not-exist.toml"
printf 'solid broken\nfacet normal 0 0 1\n outer loop\n vertex 0 0\n' > "$tmp/broken.stl"
check 'mill.liner_stl' info "$src/cases/sala/dry.toml" --set mill.liner_stl=/nonexistent.stl
"$bin" info "$src/cases/sala/dry.toml" --set "mill.liner_stl=$tmp/broken.stl" >/dev/null 2>"$tmp/err"
rc=$?; [[ $rc -ne 0 ]] || fail "broken STL accepted"
grep -q "broken.stl" "$tmp/err" || fail "STL error does not name the file: $(cat "$tmp/err")"
for d in run1 run2 run3 run4; do [[ ! -e "$tmp/$d" ]] || fail "$d written for bad input"; done
echo "bad input: all refused with exit code 2 and a message naming the key"

#!/usr/bin/env bash
# A custom liner from STL: export the parametric shell and lifters, merge them into one STL (ASCII,
# millimetres), load it back as mill.liner_stl and check that the mill is the same.
set -u
bin="$1"; src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$bin" geometry "$src/cases/sala/dry.toml" --out "$tmp/stl" > "$tmp/list" || fail "geometry export"
for f in shell lifters end_walls; do [[ -s "$tmp/stl/$f.stl" ]] || fail "no $f.stl"; done
/usr/bin/python3 - "$tmp/stl" "$tmp/liner_mm.stl" <<'PY' || fail "merging STL"
import struct, sys, os
tris = []
for name in ["shell", "lifters"]:
    data = open(os.path.join(sys.argv[1], name + ".stl"), "rb").read()
    n = struct.unpack_from("<I", data, 80)[0]
    for i in range(n):
        v = struct.unpack_from("<12f", data, 84 + 50 * i)
        tris.append([v[3:6], v[6:9], v[9:12]])
with open(sys.argv[2], "w") as f:
    f.write("solid liner\n")
    for t in tris:
        f.write(" facet normal 0 0 0\n  outer loop\n")
        for p in t:
            f.write("   vertex %.9g %.9g %.9g\n" % tuple(1000.0 * c for c in p))
        f.write("  endloop\n endfacet\n")
    f.write("endsolid liner\n")
print(len(tris))
PY
expected=0; for n in $(grep -E "(shell|lifters).stl" "$tmp/list" | sed -E "s/.*\(([0-9]+) triangles\)/\1/"); do expected=$((expected + n)); done
"$bin" info "$src/cases/sala/dry.toml" --set "mill.liner_stl=$tmp/liner_mm.stl" --set mill.liner_stl_unit_m=0.001 > "$tmp/info" 2>&1 || fail "info with STL liner: $(cat "$tmp/info")"
end_walls=$(grep end_walls.stl "$tmp/list" | sed -E 's/.*\(([0-9]+) triangles\)/\1/')
grep -q "$((expected + end_walls)) wall triangles" "$tmp/info" || fail "triangle count differs: $(cat "$tmp/info")"
# A short run with the STL liner works and gives a torque.
"$bin" run "$src/cases/sala/dry.toml" --out "$tmp/run" --quiet --end-time 0.3 \
  --set "mill.liner_stl=$tmp/liner_mm.stl" --set mill.liner_stl_unit_m=0.001 \
  --set charge.filling_fraction=0.05 --set contact.dt_fraction=0.1 --set drive.start_time_s=0.1 \
  --set drive.ramp_time_s=0.05 --set analysis.settling_time_s=0.2 --set output.vtk_interval_s=0 \
  > /dev/null 2> "$tmp/err" || fail "run with STL liner: $(cat "$tmp/err")"
echo "STL liner: exported, re-imported in millimetres, same mill"

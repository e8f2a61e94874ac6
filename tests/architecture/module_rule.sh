#!/usr/bin/env bash
# The module rule of docs/architecture.md sec. 1 on the #include lines of src/millsim: dem/, sph/ and fem/
# never include each other, nor sim/, coupling/ or app/; analysis/ and io/ (which read state)
# never include sim/, coupling/ or app/. Prints each offending file, line and include; exit 1 if any.
# Usage: module_rule.sh SOURCE_DIR   (the repository root)
set -u
src="${1:?usage: module_rule.sh SOURCE_DIR}"
lib="$src/src/millsim"
[[ -d "$lib" ]] || { echo "module rule: no $lib"; exit 2; }

lib_real=$(realpath -m "$lib")
app_real=$(realpath -m "$src/app")
# Sets `target` to the module an include of FILE names, PATH as written: the folder under
# src/millsim (or "app") it resolves to; empty for anything else (a library, a file beside it).
included_module() {
  local file="$1" path="$2" resolved
  target=""
  if [[ "$path" == ./* || "$path" == ../* || "$path" == */../* ]]; then
    resolved=$(realpath -m "$(dirname "$file")/$path")
    if [[ "$resolved" == "$lib_real"/*/* ]]; then
      resolved="${resolved#"$lib_real"/}"
      target="${resolved%%/*}"
    elif [[ "$resolved" == "$app_real"/* ]]; then
      target=app
    fi
  elif [[ "$path" == millsim/*/* ]]; then
    path="${path#millsim/}"
    target="${path%%/*}"
  elif [[ "$path" == app/* ]]; then
    target=app
  fi
}

violations=0
# check MODULE FORBIDDEN...: no file of src/millsim/MODULE includes a FORBIDDEN module.
check() {
  local module="$1"; shift
  local forbidden=" $* " file number text
  [[ -d "$lib/$module" ]] || return 0
  while IFS= read -r -d '' file; do
    while IFS=: read -r number text; do
      [[ "$text" =~ include[[:space:]]*[\<\"]([^\>\"]*)[\>\"] ]] || continue
      included_module "$file" "${BASH_REMATCH[1]}"
      if [[ -n "$target" && "$forbidden" == *" $target "* ]]; then
        echo "module rule: ${file#"$src"/}:$number: $text   ($module/ must not include $target/)"
        violations=$((violations + 1))
      fi
    done < <(grep -nE '^[[:space:]]*#[[:space:]]*include' "$file")
  done < <(find "$lib/$module" -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' \) -print0 | sort -z)
}

check dem sph fem sim coupling app
check sph dem fem sim coupling app
check fem dem sph sim coupling app
check analysis sim coupling app
check io sim coupling app

if ((violations > 0)); then
  echo "module rule: $violations offending include(s) (docs/architecture.md sec. 1; tools/module_graph.py draws the modules)"
  exit 1
fi
echo "module rule: dem/, sph/, fem/, analysis/ and io/ include only what they may"

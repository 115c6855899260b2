#!/usr/bin/env bash
# The three layers stay apart: core (include/ftcsim/core, src/core) includes only itself, Eigen, the compiler's
# intrinsics and the standard library without its I/O headers; io includes no cli. Usage: layers.sh SOURCE_DIR
set -uo pipefail
src=$1
fail=0
bad() { echo "FAIL $1: $2"; fail=$((fail + 1)); }
while IFS= read -r f; do
  while IFS= read -r line; do
    inc=$(sed -E 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*//' <<<"$line")
    case $inc in
      '"ftcsim/core/'*) ;;
      '<Eigen/'*) ;;
      '<immintrin.h>') ;;  # the compiler's own intrinsics (the batch kernel), not a dependency
      '<iostream>' | '<fstream>' | '<cstdio>' | '<filesystem>' | '<sstream>' | '<thread>' | '<mutex>')
        bad "${f#"$src"/}" "core does no I/O and no threading: $inc" ;;
      '<'*'/'* | '<'*'.h>' | '<'*'.hpp>') bad "${f#"$src"/}" "core depends on Eigen only: $inc" ;;
      '<'*) ;;  # a standard header
      *) bad "${f#"$src"/}" "core includes only core: $inc" ;;
    esac
  done < <(grep -E '^[[:space:]]*#[[:space:]]*include' "$f")
done < <(find "$src/include/ftcsim/core" "$src/src/core" -type f \( -name '*.hpp' -o -name '*.cpp' \) | sort)
while IFS= read -r f; do
  if grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*["<](ftcsim/)?cli/|CLI/CLI' "$f"; then
    bad "${f#"$src"/}" "io includes no cli"
  fi
done < <(find "$src/include/ftcsim/io" "$src/src/io" -type f \( -name '*.hpp' -o -name '*.cpp' \) | sort)
# io is three parts, each depending only downward: format <- output <- batch.
for d in "$src/include/ftcsim/io" "$src/src/io"; do
  while IFS= read -r f; do bad "${f#"$src"/}" "io files live in format/, output/ or batch/"; done < <(find "$d" -maxdepth 1 -type f)
done
for part in format output; do
  case $part in format) above='output|batch' ;; output) above='batch' ;; esac
  while IFS= read -r f; do
    if grep -nE "^[[:space:]]*#[[:space:]]*include[[:space:]]*\"(ftcsim/io/)?($above)/|^[[:space:]]*#[[:space:]]*include[[:space:]]*\"sweep_internal" "$f"; then
      bad "${f#"$src"/}" "io/$part includes only io/$part, the layers below it and core"
    fi
  done < <(find "$src/include/ftcsim/io/$part" "$src/src/io/$part" -type f | sort)
done
# The core knows no file format: no string in it names a scenario section or a key under one (io/format/fields.cpp
# names the core's fields).
sections='robot|faults|controller|trajectory|initial_pose|sensors|simulation'
while IFS= read -r f; do
  hit=$(grep -v '^[[:space:]]*#[[:space:]]*include' "$f" | grep -oE '"([^"\\]|\\.)*"' |
    grep -E "(^\"|[^a-z_])($sections)(\.|:| section)" | head -1)
  [[ -z $hit ]] || bad "${f#"$src"/}" "core names a scenario key: $hit"
done < <(find "$src/include/ftcsim/core" "$src/src/core" -type f \( -name '*.hpp' -o -name '*.cpp' \) | sort)
# The Python module sits beside the CLI: neither includes the other, and the core and io include neither.
while IFS= read -r f; do
  if grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*["<](\.\./)*(cli/|CLI/CLI|commands\.hpp)' "$f"; then
    bad "${f#"$src"/}" "the Python module includes no CLI"
  fi
done < <(find "$src/src/python" -type f -name '*.cpp' | sort)
while IFS= read -r f; do
  if grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*<pybind11/' "$f"; then
    bad "${f#"$src"/}" "only src/python includes pybind11"
  fi
done < <(find "$src/include" "$src/src/core" "$src/src/io" "$src/src/cli" -type f \( -name '*.hpp' -o -name '*.cpp' \) | sort)
n=$(find "$src/include/ftcsim/core" "$src/src/core" -type f | wc -l)
[[ $n -gt 10 ]] || bad "$src" "found only $n core files: wrong source dir?"
echo "layers: $n core files checked, $fail problem(s)"
[[ $fail -eq 0 ]]

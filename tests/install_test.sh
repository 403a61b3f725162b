#!/usr/bin/env bash
# cmake --install into a scratch prefix, then use what it installed as a user
# would: the dca executable, find_package(dca) from the out-of-tree example
# (examples/cpp), and the Python module; each gives the build tree's gamma.
#   install_test.sh BUILD_DIR SOURCE_DIR PYTHON
set -euo pipefail
build=$1 src=$2 python=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
check() {  # check WHAT EXPECTED GOT
  if [ "$2" = "$3" ]; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL: $1: expected '$2', got '$3'"
  fi
}
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
p=$tmp/prefix
for f in bin/dca lib/libdca_core.a lib/libdca_studies.a include/dca/core/simulation.hpp \
  include/dca/studies/study.hpp lib/cmake/dca/dcaConfig.cmake share/man/man1/dca.1 \
  share/bash-completion/completions/dca; do
  check "installed $f" yes "$([ -f "$p/$f" ] && echo yes || echo no)"
done
pydir=$(find "$p/lib" -path '*-packages/dca/__init__.py' -printf '%h\n' | head -1)
check "installed Python package" yes "$([ -n "$pydir" ] && echo yes || echo no)"

scene=$src/scenes/free_droplet_quick.json
gamma_of_json() { "$python" -c 'import json, sys; print(repr(json.load(sys.stdin)["gamma"]))'; }
ref=$("$build/cli/dca" run "$scene" --threads 2 --json -q | gamma_of_json)
check "installed dca run gives the build tree's gamma" "$ref" \
  "$("$p/bin/dca" run "$scene" --threads 2 --json -q | gamma_of_json)"
check "installed dca --version" yes \
  "$("$p/bin/dca" --version | grep -q 'physics version' && echo yes || echo no)"

# The example, configured against the installed package only.
cmake -S "$src/examples/cpp" -B "$tmp/example" -DCMAKE_PREFIX_PATH="$p" \
  -DCMAKE_BUILD_TYPE=Release >"$tmp/example.log" 2>&1 || { cat "$tmp/example.log"; exit 1; }
cmake --build "$tmp/example" >>"$tmp/example.log" 2>&1 || { cat "$tmp/example.log"; exit 1; }
out=$("$tmp/example/run_scene" "$scene" threads=2)
check "example run_scene's gamma" "$ref" \
  "$(echo "$out" | awk '$1 == "gamma" {print $2}' | "$python" -c 'import sys; print(repr(float(sys.stdin.read())))')"

# The installed Python module, away from the build tree.
got=$(cd "$tmp" && PYTHONPATH="$(dirname "$pydir")" "$python" -c \
  "import dca, sys; assert dca.__file__.startswith('$p'), dca.__file__; print(repr(dca.run('$scene', threads=2)['gamma']))")
check "installed Python module's gamma" "$ref" "$got"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

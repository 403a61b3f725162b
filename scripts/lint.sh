#!/usr/bin/env bash
# Style checks, run first by scripts/test.sh (CI): every tracked C++ file is
# as .clang-format says (clang-format --dry-run -Werror; fix with
# `clang-format -i FILE`), and the Python of reports/, scripts/, the module
# (cli/python) and its tests passes flake8 (.flake8).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t cxx < <(git ls-files '*.cpp' '*.hpp' '*.h')
clang-format --dry-run -Werror "${cxx[@]}"
echo "lint: ${#cxx[@]} C++ files formatted as .clang-format says"
mapfile -t py < <(git ls-files 'reports/*.py' 'scripts/*.py' 'cli/python/*.py' 'tests/python/*.py')
/usr/bin/python3 -m flake8 "${py[@]}"
echo "lint: ${#py[@]} Python files pass flake8"

# shellcheck shell=bash
# Sourced by scripts/sanitize.sh and scripts/fuzz.sh: the ASan + UBSan build of
# dca (clang) in ./build-asan and the sanitizer options (tests/fuzz/README.md).

DCA_ASAN_BUILD=${SANITIZE_BUILD_DIR:-build-asan}
# shellcheck disable=SC2034  # used by the scripts that source this file
DCA_FUZZ_TARGETS=(scene study lab_csv)

# Any report stops the process with a non-zero exit; leaks are reported.
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:print_summary=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1:print_summary=1}
if [ -z "${ASAN_SYMBOLIZER_PATH:-}" ] && command -v llvm-symbolizer >/dev/null 2>&1; then
  ASAN_SYMBOLIZER_PATH=$(command -v llvm-symbolizer)
  export ASAN_SYMBOLIZER_PATH
fi

# Configures (once) and builds the given targets with clang, -O1 and line tables.
dca_asan_build() {
  if ! command -v clang++ >/dev/null 2>&1; then
    echo "sanitize: clang++ not found (scripts/setup.sh installs clang)" >&2
    return 1
  fi
  local launcher=()
  if command -v ccache >/dev/null 2>&1; then
    export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  fi
  if [ ! -f "$DCA_ASAN_BUILD/CMakeCache.txt" ]; then
    CC=clang CXX=clang++ cmake -S . -B "$DCA_ASAN_BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      "${launcher[@]}" \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
      -DDCA_SANITIZE=address,undefined -DDCA_FUZZ=ON -DDCA_BUILD_BENCH=OFF >/dev/null
  fi
  cmake --build "$DCA_ASAN_BUILD" -j "$(nproc)" --target "$@"
}

#!/usr/bin/env bash
# One entry point for developers and CI. Each command installs what is missing first.
#   ./build.sh studio [FILE]   build and start mgstudio on FILE, or on the built-in demo
#                              project (written to build/demo by `mgtool demo`, synchronised)
#   ./build.sh test            check the formatting, build, clang-tidy over the sources changed
#                              since they were checked clean, then run the whole test suite
#                              (unit, CLI, GUI under Xvfb, then core tests and bounded fuzzing
#                              under ASan + UBSan)
#   ./build.sh lint            clang-format and clang-tidy over every source; rewrites the clean
#                              stamps (tools/check-style.sh --all)
#   ./build.sh bench           build and run the reader benchmark, then mgtool bench distance
#   ./build.sh build           just build the dev preset
set -euo pipefail
cd "$(dirname "$0")"
cmd="${1:-build}"
[ $# -gt 0 ] && shift

jobs="$(nproc)"
# Warnings are errors in CI. Locally the cached setting is kept, so switching between the two
# does not flip the compile flags (and rebuild everything) on every call.
werror_arg=()
[ "${CI:-}" = "true" ] && werror_arg=(-DMG_WERROR=ON)
export CCACHE_DIR="${CCACHE_DIR:-$PWD/build/.ccache}"

configure_and_build() {  # preset [targets...]
  local preset="$1"; shift
  cmake --preset "$preset" "${werror_arg[@]}" > "build/configure-$preset.log" 2>&1 \
    || { cat "build/configure-$preset.log"; exit 1; }
  cmake --build --preset "$preset" -j "$jobs" "$@"
}

packaging/install-deps.sh
mkdir -p build
case "$cmd" in
  build)
    configure_and_build dev ;;
  studio)
    configure_and_build dev --target mgstudio --target mgtool
    if [ $# -eq 0 ]; then
      # The built-in demo project: written, made a project, synchronised and its motion graph
      # built once.
      if [ ! -f build/demo/demo.mgproj ]; then
        build/dev/app/mgtool/mgtool demo build/demo
        build/dev/app/mgtool/mgtool project create build/demo/demo.mgproj --manifest build/demo/manifest.csv
        build/dev/app/mgtool/mgtool sync build/demo/demo.mgproj > /dev/null
      fi
      if [ ! -f build/demo/demo.mggraph ]; then
        build/dev/app/mgtool/mgtool build build/demo/demo.mgproj -o build/demo/demo.mggraph > /dev/null
      fi
      set -- build/demo/demo.mgproj
    fi
    exec build/dev/app/mgstudio/mgstudio "$@" ;;
  test)
    tools/check-style.sh --format-only
    configure_and_build dev
    tools/check-style.sh
    # GUI tests need an X server: one Xvfb for the whole run.
    xvfb-run -a -s "-screen 0 1280x1024x24" ctest --preset dev
    configure_and_build asan
    ctest --preset asan ;;
  lint)
    configure_and_build dev
    tools/check-style.sh --all ;;
  bench)
    configure_and_build dev --target bench_readers mgtool
    build/dev/tests/bench/bench_readers "$@"
    build/dev/app/mgtool/mgtool bench distance ;;
  *)
    echo "usage: ./build.sh studio [FILE] | test | lint | bench | build" >&2
    exit 2 ;;
esac

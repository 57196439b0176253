#!/usr/bin/env bash
# Style, checked rather than hoped for: clang-format over every tracked C++ source
# (.clang-format), then clang-tidy (.clang-tidy) over the sources of core/, app/ and editor/ with
# the dev build's compile commands, every finding an error. `--format-only` stops after
# clang-format: ./build.sh test runs that (seconds); clang-tidy takes about 18 s a file on this
# machine's two cores, so it runs in ./build.sh lint. Fix formatting with:
#   git ls-files '*.cpp' '*.h' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t sources < <(git ls-files '*.cpp' '*.h')
clang-format --dry-run -Werror "${sources[@]}"
echo "check-style: clang-format: ${#sources[@]} files formatted"
[ "${1:-}" = "--format-only" ] && exit 0
[ -f build/dev/compile_commands.json ] || { echo "check-style: build the dev preset first" >&2; exit 1; }
# Generated Qt files (moc, rcc) are not ours; the regex keeps our own folders.
run-clang-tidy -quiet -p build/dev -j "$(nproc)" -warnings-as-errors='*' \
  "^$PWD/(core|app|editor)/.*\.cpp$" > build/clang-tidy.log 2>&1 || { grep -E "(warning|error):" build/clang-tidy.log | sort -u | head -n 60; exit 1; }
echo "check-style: clang-tidy: no findings"

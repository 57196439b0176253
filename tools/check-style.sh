#!/usr/bin/env bash
# Style, checked rather than hoped for: clang-format over every tracked C++ source
# (.clang-format), then clang-tidy (.clang-tidy) over the sources of core/, app/ and editor/ with
# the dev build's compile commands, every finding an error.
#   tools/check-style.sh --format-only   clang-format only (seconds; before the build)
#   tools/check-style.sh                 clang-tidy over the sources not known to be clean: a
#                                        source is clean when nothing changed in it, its project
#                                        headers, .clang-tidy or clang-tidy since it was checked
#                                        (tools/tidy-stamps.py); ./build.sh test runs this
#   tools/check-style.sh --all           clang-tidy over every source, then the clean stamps are
#                                        rewritten (tools/clang-tidy.stamps, to commit); ./build.sh
#                                        lint runs this (about 8 minutes on two cores)
# Fix formatting with:
#   git ls-files '*.cpp' '*.h' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-changed}"
mapfile -t sources < <(git ls-files '*.cpp' '*.h')
clang-format --dry-run -Werror "${sources[@]}"
echo "check-style: clang-format: ${#sources[@]} files formatted"
[ "$mode" = "--format-only" ] && exit 0
[ -f build/dev/compile_commands.json ] || { echo "check-style: build the dev preset first" >&2; exit 1; }
if [ "$mode" = "--all" ]; then
  mapfile -t files < <(tools/tidy-stamps.py all)
else
  mapfile -t files < <(tools/tidy-stamps.py stale)
fi
if [ "${#files[@]}" -eq 0 ]; then
  echo "check-style: clang-tidy: every source is unchanged since it was checked clean"
  exit 0
fi
echo "check-style: clang-tidy over ${#files[@]} source(s)"
# Generated Qt files (moc, rcc) are not ours: only the files listed are checked.
paths=()
for f in "${files[@]}"; do paths+=("^$PWD/$f\$"); done
regex="$(IFS='|'; echo "${paths[*]}")"
run-clang-tidy -quiet -p build/dev -j "$(nproc)" "$regex" > build/clang-tidy.log 2>&1 \
  || { grep -E "(warning|error):" build/clang-tidy.log | sed 's/\x1b\[[0-9;]*m//g' | sort -u | head -n 60; exit 1; }
if [ "$mode" = "--all" ]; then
  tools/tidy-stamps.py record --all
  echo "check-style: clang-tidy: no findings; tools/clang-tidy.stamps rewritten (commit it)"
else
  tools/tidy-stamps.py record "${files[@]}"
  echo "check-style: clang-tidy: no findings"
fi

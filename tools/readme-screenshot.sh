#!/usr/bin/env bash
# Regenerates docs/images/editor.png, the README's picture: the built-in demo performer as a
# synchronised project with its motion graph, opened in mgstudio under Xvfb.
#   tools/readme-screenshot.sh            (after ./build.sh build)
set -euo pipefail
cd "$(dirname "$0")/.."
tool=build/dev/app/mgtool/mgtool
studio=build/dev/app/mgstudio/mgstudio
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$tool" demo "$out/demo" > /dev/null
"$tool" project create "$out/demo/demo.mgproj" --manifest "$out/demo/manifest.csv" > /dev/null
"$tool" sync "$out/demo/demo.mgproj" > /dev/null
"$tool" build "$out/demo/demo.mgproj" -o "$out/demo/demo.mggraph" > /dev/null
xvfb-run -a -s "-screen 0 1600x1000x24" "$studio" "$out/demo/demo.mgproj" --frame 420 --size 1500x900 --dock graph \
  --screenshot docs/images/editor.png
echo "wrote docs/images/editor.png"

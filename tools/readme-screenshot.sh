#!/usr/bin/env bash
# Regenerates docs/images/editor.png, the README's picture: the built-in demo performer as a
# synchronised project with its motion graph, opened in mgstudio under Xvfb; then the user
# guide's pictures (review.png, trace.png, report.png, live.png, project.png).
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

# docs/images/review.png, the user guide's "Reviewing transitions" picture: the demo graph's
# transition with the most foot skate (from hands on hips into the golf swing) selected in the
# Transitions dock, paused in the middle of its blend.
edge=$("$tool" review "$out/demo/demo.mggraph" --json | python3 -c '
import json, sys
rows = json.load(sys.stdin)["transitions"]
print(max(rows, key=lambda r: (r["foot_skate_cm"], -r["edge"]))["edge"])')
xvfb-run -a -s "-screen 0 1600x1000x24" "$studio" "$out/demo/demo.mgproj" --size 1500x900 --transition "$edge" \
  --screenshot docs/images/review.png
echo "wrote docs/images/review.png (transition $edge)"

# docs/images/trace.png, the user guide's rewind picture: the demo's right curls played through
# the graph, paused where the search starts the first curl, the Search trace dock in front.
xvfb-run -a -s "-screen 0 1600x1000x24" "$studio" "$out/demo/demo.mgproj" --size 1500x900 --play demo_curl_right \
  --screenshot docs/images/trace.png
echo "wrote docs/images/trace.png"

# docs/images/report.png: the top of the review report (File > Export review) as Chromium shows it.
xvfb-run -a -s "-screen 0 1600x1000x24" "$studio" "$out/demo/demo.mgproj" --size 1500x900 \
  --export-review "$out/demo/demo.review.html"
chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
  --disable-component-update --disable-sync --user-data-dir="$out/chromium" --hide-scrollbars \
  --window-size=1200,1300 --screenshot="$PWD/docs/images/report.png" "file://$out/demo/demo.review.html" 2> /dev/null
echo "wrote docs/images/report.png"

# docs/images/live.png, the user guide's Live mode picture: the demo's first take's two forearm
# sensors turned into Wii Remote captures (WiiBrew's calibration block, counts = zero + g x
# (one - zero) on the remote's axes x, -z, y, as the tests make them, but for Python's rounding of
# halves to even), replayed through the Live dock, 2.3 s in (the avatar curls its right arm).
python3 - "$out/demo" <<'PY'
import csv, sys, os
d = sys.argv[1]
rows = list(csv.reader(open(os.path.join(d, "manifest.csv"))))
data = list(csv.reader(open(os.path.join(d, rows[1][3]))))[1:]
zero, one = (521, 521, 521), (627, 626, 632)
for side, col in (("left", 1), ("right", 4)):
    lines = ["# hid: 057e 0306 bluetooth", "# section: stream", "0.000000 20000000000078",
             "0.004000 210000900016828282159c9c9e38403e000000000000"]
    t0 = float(data[0][0])
    for r in data:
        x, y, z = (float(v) for v in r[col:col + 3])
        g = (x, -z, y)
        c = [min(1023, max(0, round(zero[a] + g[a] * (one[a] - zero[a])))) for a in range(3)]
        b = (0x31, (c[0] & 3) << 5, ((c[1] & 2) << 4) | ((c[2] & 2) << 5), c[0] >> 2, c[1] >> 2, c[2] >> 2)
        lines.append("%.6f %s" % (float(r[0]) - t0 + 0.01, "".join("%02x" % v for v in b)))
    open(os.path.join(d, side + ".txt"), "w").write("\n".join(lines) + "\n")
PY
xvfb-run -a -s "-screen 0 1600x1000x24" "$studio" "$out/demo/demo.mgproj" --size 1280x800 \
  --replay "$out/demo/left.txt=left_forearm" --replay "$out/demo/right.txt=right_forearm" --live-seconds 2.3 \
  --screenshot docs/images/live.png
echo "wrote docs/images/live.png"

# docs/images/project.png, the user guide's "Making a project" picture: UTD-MHAD's first performer
# (trial 1 of the eight actions the evaluation uses, copied from ../shared/data), each take labelled
# with its action over the whole take and its wrist sensor synchronised, the throw shown with its
# measured and virtual acceleration.
python3 - "$out/utd" "$(cd ../shared/data/utd-mhad && pwd)" <<'PY'
import csv, os, shutil, sys
out, data = sys.argv[1], sys.argv[2]
os.makedirs(out)
actions = ["throw", "arm_curl", "tennis_swing", "tennis_serve", "basketball_shoot", "baseball_swing", "bowling",
           "boxing"]
rows = [r for r in csv.DictReader(open(os.path.join(data, "manifest.csv")))
        if r["subject"] == "1" and r["trial"] == "1" and r["action"] in actions]
rows.sort(key=lambda r: actions.index(r["action"]))
with open(os.path.join(out, "manifest.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    for r in rows:
        for key in ("motion", "sensor"):  # copied into the scratch folder: the project reads only its own
            shutil.copy(os.path.join(data, r[key]), os.path.join(out, r[key]))
        w.writerow(r)
PY
"$tool" project create "$out/utd/s1.mgproj" --manifest "$out/utd/manifest.csv" > /dev/null
"$tool" sync "$out/utd/s1.mgproj" > /dev/null
xvfb-run -a -s "-screen 0 1600x1000x24" "$studio" "$out/utd/s1.mgproj" --frame 26 --sensor 0 --dock signal \
  --size 1280x800 --screenshot docs/images/project.png
echo "wrote docs/images/project.png"

#!/usr/bin/env python3
"""Why an unknown arm circle starts a known motion (docs/evaluation-protocol.md): plots the wrist
accelerometer and gyroscope of one UTD-MHAD subject's four trials of the arm circle and of the
arm motions it is taken for, aligned at motion onset as `match` sees it (the trailing 0.4 s
window's RMS deviation reaching 0.05 g).

    tools/plot-utd-onsets.py [--subject 1] [-o docs/images/utd-arm-raise.png]

Needs matplotlib (Debian: python3-matplotlib); not part of the build.
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ACTIONS = [("draw_circle_cw", "a09"), ("basketball_shoot", "a07"), ("throw", "a05"), ("baseball_swing", "a14"), ("boxing", "a13")]


def read(path):
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return [[float(x) for x in r] for r in rows[1:]]  # time_s, acc xyz (g), gyro xyz (deg/s)


def onset(rows, rate=50.0, window_s=0.4, level=0.05):
    w = int(round(window_s * rate))
    for i in range(w, len(rows) + 1):
        acc = [r[1:4] for r in rows[i - w:i]]
        mean = [sum(a[k] for a in acc) / w for k in range(3)]
        if (sum(sum((a[k] - mean[k]) ** 2 for k in range(3)) for a in acc) / w) ** 0.5 >= level:
            return rows[i - 1][0]
    return rows[0][0]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--subject", type=int, default=1)
    ap.add_argument("--data", default=os.path.join(ROOT, "../shared/data/utd-mhad"))
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "docs/images/utd-arm-raise.png"))
    a = ap.parse_args()
    fig, ax = plt.subplots(len(ACTIONS), 2, figsize=(10, 2.0 * len(ACTIONS)), sharex=True)
    for row, (name, code) in enumerate(ACTIONS):
        for trial in range(1, 5):
            rows = read(os.path.join(a.data, f"{code}_s{a.subject}_t{trial}.accel.csv"))
            t0 = onset(rows)
            keep = [r for r in rows if -0.3 <= r[0] - t0 <= 1.5]
            t = [r[0] - t0 for r in keep]
            for k, colour in enumerate("rgb"):
                ax[row, 0].plot(t, [r[1 + k] for r in keep], colour, lw=0.8, alpha=0.7)
                ax[row, 1].plot(t, [r[4 + k] for r in keep], colour, lw=0.8, alpha=0.7)
        ax[row, 0].set_ylabel(name.replace("_", " "), fontsize=8)
        for c in range(2):
            ax[row, c].axvspan(0, 0.5, color="0.9")
            ax[row, c].tick_params(labelsize=7)
    ax[0, 0].set_title("acceleration x y z (g)", fontsize=9)
    ax[0, 1].set_title("angular rate x y z (deg/s)", fontsize=9)
    for c in range(2):
        ax[-1, c].set_xlabel("s since onset (grey: the first half second)", fontsize=8)
    fig.suptitle(f"UTD-MHAD subject {a.subject}, right wrist, trials 1-4 of each action", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.output, dpi=72)
    print(a.output)


if __name__ == "__main__":
    main()

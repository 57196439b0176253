#!/usr/bin/env python3
"""The UTD-MHAD reference protocol (docs/evaluation-protocol.md): same-subject runs for subjects
1-6 and the cross-subject run, for a mode and settings; prints the tables the docs show.

    tools/eval-utd.py [--mode match] [--set KEY=VALUE ...] [--split test|validation] [--seed N] [--filler [LIST]]

--split validation trains on trial 1 and tests on trial 2 (used to choose the match settings);
test (the protocol) trains on trials 1,2 and tests on trials 3,4. --unknown LIST replaces the two
unknown actions (with more of the dataset's other actions Type II is measured on more takes).
--filler adds filler actions to the database (match mode; without a list, the eleven other
right-arm actions the docs use).
"""
import argparse
import json
import os
import subprocess
import sys

ACTIONS = "arm_curl,tennis_swing,tennis_serve,basketball_shoot,baseball_swing,bowling,boxing,throw"
UNKNOWN = "draw_circle_cw,jog"
# The dataset's other right-arm actions, used as fillers with --filler (not draw_circle_ccw).
FILLERS = "arm_cross,catch,clap,draw_triangle,draw_x,knock,pickup_throw,push,swipe_left,swipe_right,wave"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(mgtool, manifest, train, test, mode, sets, seed, unknown=UNKNOWN, filler=None):
    cmd = [mgtool, "eval", "--manifest", manifest, "--train", train, "--test", test, "--actions", ACTIONS,
           "--unknown", unknown, "--mode", mode, "--seed", str(seed), "--json"]
    for s in sets:
        cmd += ["--set", s]
    if filler:
        cmd += ["--filler", filler]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mode", default="match")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--split", choices=["test", "validation"], default="test")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--mgtool", default=os.path.join(ROOT, "build/dev/app/mgtool/mgtool"))
    ap.add_argument("--manifest", default=os.path.join(ROOT, "../shared/data/utd-mhad/manifest.csv"))
    ap.add_argument("--no-cross", action="store_true")
    ap.add_argument("--unknown", default=UNKNOWN,
                    help="unknown actions (the protocol's two by default; more give a finer Type II when choosing settings)")
    ap.add_argument("--filler", nargs="?", const=FILLERS, default=None,
                    help=f"filler actions (default with the flag: {FILLERS})")
    a = ap.parse_args()
    train, test = ("1,2", "3,4") if a.split == "test" else ("1", "2")
    rs = [run(a.mgtool, a.manifest, f"subject={s};trial={train}", f"subject={s};trial={test}", a.mode, a.set, a.seed, a.unknown, a.filler) for s in range(1, 7)]
    mean = lambda xs: sum(xs) / len(xs)
    print(f"mode {a.mode} {' '.join(a.set)} split {a.split} seed {a.seed}" + (f" fillers {a.filler}" if a.filler else ""))
    print("| action | CR | IR | NR |\n|---|---|---|---|")
    for act in ACTIONS.split(","):
        print(f"| {act} | " + " | ".join(f"{mean([r['actions'][act][k] for r in rs]):.2f}" for k in ("cr", "ir", "nr")) + " |")
    print("accuracy per subject: " + " ".join(f"{r['accuracy']:.2f}" for r in rs))
    print("Type I per subject:   " + " ".join(f"{r['type1_error']:.2f}" for r in rs))
    print(f"mean: accuracy {mean([r['accuracy'] for r in rs]):.3f}  Type I {mean([r['type1_error'] for r in rs]):.3f}  Type II "
          + (" / ".join(f"{u} {mean([r['type2_error'][u] for r in rs]):.2f}" for u in a.unknown.split(","))
             if a.unknown == UNKNOWN else f"mean {mean([mean(list(r['type2_error'].values())) for r in rs]):.2f}"
             + " (" + " / ".join(f"{u} {mean([r['type2_error'].get(u, 0) for r in rs]):.2f}" for u in UNKNOWN.split(",")) + ")")
          + f"  lag median {mean([r['lag_s']['median'] for r in rs]):.2f} s  p90 {mean([r['lag_s']['p90'] for r in rs]):.2f} s"
          + f"  search {mean([r['search_us_per_frame'] for r in rs]):.1f} us/frame")
    if a.split == "test" and not a.no_cross and a.unknown == UNKNOWN:
        x = run(a.mgtool, a.manifest, "subject=1,2,3,4", "subject=5,6", a.mode, a.set, a.seed, filler=a.filler)
        print(f"cross-subject: accuracy {x['accuracy']:.3f}  Type I {x['type1_error']:.3f}  Type II "
              + " / ".join(f"{u} {x['type2_error'][u]:.2f}" for u in UNKNOWN.split(","))
              + f"  lag median {x['lag_s']['median']:.2f} s  p90 {x['lag_s']['p90']:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The UTD-MHAD reference protocol (docs/evaluation-protocol.md) in two modes that keep the
subjects settings are chosen on apart from those they are reported on:

    tools/eval-utd.py --choose [--split validation|test] [--mode match] [--set KEY=VALUE ...] [--seed N[,N...]] ...
    tools/eval-utd.py --report [--mode match] [--set KEY=VALUE ...] ...

--choose runs on subjects 1-3 only: same-subject runs (--split validation trains on trial 1 and
tests on trial 2; test trains on trials 1,2 and tests on 3,4) and, for the cross-subject case,
leave-one-subject-out among them (a graph of the other two, every trial, tried by the third's
trials 3,4). Choose settings with it, as often as needed.

--report runs on subjects 4-6, the protocol's test: same-subject (trials 1,2 -> 3,4) and a graph
of subjects 1-3 (every trial) tried by subjects 4-6 (trials 3,4). Run it once per setting that is
reported, never to choose: every report run is appended to docs/notes/report-ledger.jsonl (date,
commit, command, settings, figures), and a setting reported before is said so. --unknown LIST replaces the two
unknown actions (with more of the dataset's other actions Type II is measured on more takes).
--filler adds filler actions to the database (match mode; without a list, the eleven other
right-arm actions the docs use). --seed 1,2,3,4 repeats each run with those test-stream seeds and
prints the mean and range over them (one take moves an unknown's Type II by 0.08 on the test
split, 0.17 on validation).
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
CHOOSE = (1, 2, 3)  # every setting is chosen on these
REPORT = (4, 5, 6)  # and reported on these, once
LEDGER = "docs/notes/report-ledger.jsonl"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(mgtool, manifest, train, test, mode, sets, seed, unknown=UNKNOWN, filler=None, filler_train=None):
    cmd = [mgtool, "eval", "--manifest", manifest, "--train", train, "--test", test, "--actions", ACTIONS,
           "--unknown", unknown, "--mode", mode, "--seed", str(seed), "--json"]
    for s in sets:
        cmd += ["--set", s]
    if filler:
        cmd += ["--filler", filler]
    if filler_train:
        cmd += ["--filler-train", filler_train]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def quantile(v, q):
    """The q-quantile of sorted v, interpolated between ranks (as mgtool eval's); nan for none."""
    if not v:
        return float("nan")
    pos = q * (len(v) - 1)
    i = int(pos)
    return v[i] + (pos - i) * (v[min(len(v) - 1, i + 1)] - v[i])


def summary(rs, unknown):
    """The mean over subjects of a run's figures: accuracy, Type I, Type II per unknown, lag median and p90."""
    # A run that recognised no take has no lag (null): the lag means are over the runs that have one.
    mean = lambda xs: (lambda v: sum(v) / len(v) if v else float("nan"))([x for x in xs if x is not None])
    out = {"accuracy": mean([r["accuracy"] for r in rs]), "type1": mean([r["type1_error"] for r in rs]),
           "lag": mean([r["lag_s"]["median"] for r in rs]), "p90": mean([r["lag_s"]["p90"] for r in rs]),
           "us": mean([r["search_us_per_frame"] for r in rs])}
    # Seconds of wrong action per unknown take, over every unknown take of the runs (not a mean of medians).
    wrong = sorted(t["wrong_s"] for r in rs for t in r["takes"] if t["unknown"])
    out["wrong_median"], out["wrong_p90"] = quantile(wrong, 0.5), quantile(wrong, 0.9)
    for u in unknown.split(","):
        out[u] = mean([r["type2_error"].get(u, 0) for r in rs])
    out["type2_mean"] = mean([out[u] for u in unknown.split(",")])
    return out


def line(m, unknown, protocol):
    t2 = (" / ".join(f"{u} {m[u]:.2f}" for u in unknown.split(",")) if protocol
          else f"mean {m['type2_mean']:.2f} (" + " / ".join(f"{u} {m.get(u, 0):.2f}" for u in UNKNOWN.split(",")) + ")")
    return (f"accuracy {m['accuracy']:.3f}  Type I {m['type1']:.3f}  Type II {t2}"
            f"  wrong_s median {m['wrong_median']:.2f} p90 {m['wrong_p90']:.2f}"
            f"  lag median {m['lag']:.3f} s  p90 {m['p90']:.2f} s  search {m['us']:.1f} us/frame")


def filler_rows(a, subject, subjects):
    """The filter the fillers' takes come from: the subject's own (or every subject's of the mode) given trials."""
    if not a.filler_trials and not a.filler_all_subjects:
        return None  # the train filter
    who = ",".join(map(str, subjects)) if a.filler_all_subjects else str(subject)
    return f"subject={who}" + (f";trial={a.filler_trials}" if a.filler_trials else "")


def main():
    ap = argparse.ArgumentParser()
    which = ap.add_mutually_exclusive_group(required=True)
    which.add_argument("--choose", action="store_true", help=f"subjects {CHOOSE} only: to choose settings on")
    which.add_argument("--report", action="store_true",
                       help=f"subjects {REPORT}: the test, once per setting reported (logged in {LEDGER})")
    ap.add_argument("--mode", default="match")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--split", choices=["test", "validation"], default="test")
    ap.add_argument("--seed", default="1",
                    help="seed of the test stream's order and rest; a list (1,2,3,4) runs each and adds the mean and range over them")
    ap.add_argument("--mgtool", default=os.path.join(ROOT, "build/dev/app/mgtool/mgtool"))
    ap.add_argument("--manifest", default=os.path.join(ROOT, "../shared/data/utd-mhad/manifest.csv"))
    ap.add_argument("--no-cross", action="store_true")
    ap.add_argument("--unknown", default=UNKNOWN,
                    help="unknown actions (the protocol's two by default; more give a finer Type II when choosing settings)")
    ap.add_argument("--filler", nargs="?", const=FILLERS, default=None,
                    help=f"filler actions (default with the flag: {FILLERS})")
    ap.add_argument("--filler-trials", default=None,
                    help="trials the fillers' takes come from (default: the train trials); they are never played, so 1,2,3,4 may be used")
    ap.add_argument("--filler-all-subjects", action="store_true",
                    help="the fillers' takes come from every subject (of --filler-trials, default all four), not only the tested one")
    a = ap.parse_args()
    if a.report and a.split != "test":
        ap.error("--report runs the protocol's test split only (trials 1,2 -> 3,4)")
    subjects = CHOOSE if a.choose else REPORT
    seeds = [int(x) for x in a.seed.split(",")]
    train, test = ("1,2", "3,4") if a.split == "test" else ("1", "2")
    protocol = a.unknown == UNKNOWN
    mean = lambda xs: sum(xs) / len(xs)
    runs = {sd: [run(a.mgtool, a.manifest, f"subject={s};trial={train}", f"subject={s};trial={test}", a.mode, a.set, sd,
                     a.unknown, a.filler,
                     filler_rows(a, s, subjects)) for s in subjects] for sd in seeds}
    everything = [r for rs in runs.values() for r in rs]
    print(("REPORT on subjects 4-6 (settings must have been chosen on 1-3)" if a.report else "CHOOSE on subjects 1-3")
          + f": mode {a.mode} {' '.join(a.set)} split {a.split} seed {a.seed}" + (f" fillers {a.filler}" if a.filler else "")
          + (f" (trials {a.filler_trials})" if a.filler_trials else "")
          + (" (every subject)" if a.filler_all_subjects else ""))
    print("| action | CR | IR | NR |\n|---|---|---|---|")
    for act in ACTIONS.split(","):
        print(f"| {act} | " + " | ".join(f"{mean([r['actions'][act][k] for r in everything]):.2f}" for k in ("cr", "ir", "nr")) + " |")
    ms = []
    for sd, rs in runs.items():
        tag = f" (seed {sd})" if len(seeds) > 1 else ""
        ms.append(summary(rs, a.unknown))
        print(f"accuracy per subject {subjects}{tag}: " + " ".join(f"{r['accuracy']:.2f}" for r in rs))
        print(f"Type I per subject{tag}:   " + " ".join(f"{r['type1_error']:.2f}" for r in rs))
        print(f"mean{tag}: " + line(ms[-1], a.unknown, protocol))
    if len(seeds) > 1:
        keys = ["accuracy", "type1"] + (a.unknown.split(",") if protocol else ["type2_mean"]) + ["wrong_median", "lag", "p90"]
        print(f"over seeds {a.seed}: " + "  ".join(
            f"{k} {mean([m[k] for m in ms]):.3f} [{min(m[k] for m in ms):.2f}, {max(m[k] for m in ms):.2f}]" for k in keys))
    cross = []
    if a.split == "test" and not a.no_cross:
        # Report: a graph of the subjects settings were chosen on, tried by the others. Choose:
        # leave one subject out among 1-3.
        pairs = ([(",".join(map(str, CHOOSE)), ",".join(map(str, REPORT)))] if a.report else
                 [(",".join(str(o) for o in CHOOSE if o != s), str(s)) for s in CHOOSE])
        for sd in seeds:
            for graph_of, tried_by in pairs:
                x = run(a.mgtool, a.manifest, f"subject={graph_of}", f"subject={tried_by};trial=3,4", a.mode, a.set, sd,
                        a.unknown, filler=a.filler)
                cross.append({"graph_of": graph_of, "tried_by": tried_by, "seed": sd, **summary([x], a.unknown)})
                print(f"cross-subject, graph of {graph_of} tried by {tried_by}{f' (seed {sd})' if len(seeds) > 1 else ''}: "
                      + line(cross[-1], a.unknown, protocol))
        if len(cross) > 1:
            print("cross-subject mean: " + line({k: mean([c[k] for c in cross]) for k in cross[0]
                                                 if k not in ("graph_of", "tried_by", "seed")}, a.unknown, protocol))
    if a.report:
        ledger(a, ms, cross)
    return 0


def ledger(a, ms, cross):
    """Appends this report run to the ledger, saying so when the same setting was reported before."""
    import datetime
    path = os.path.join(ROOT, LEDGER)
    key = {"mode": a.mode, "set": sorted(a.set), "filler": a.filler, "filler_trials": a.filler_trials,
           "filler_all_subjects": a.filler_all_subjects, "unknown": a.unknown}
    before = []
    if os.path.exists(path):
        with open(path) as f:
            before = [json.loads(l) for l in f if l.strip()]
    seen = [e for e in before if e.get("key") == key]
    if seen:
        print(f"note: this setting was reported before ({', '.join(e['date'] for e in seen)}); a setting reported "
              "more than once is a setting chosen on the test")
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    entry = {"date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"), "commit": commit,
             "command": " ".join(sys.argv[1:]), "key": key, "seeds": a.seed,
             "same_subject": ms, "cross_subject": cross}
    with open(path, "a") as f:
        f.write(json.dumps(entry) + "\n")
    print(f"logged in {LEDGER}")


if __name__ == "__main__":
    sys.exit(main())

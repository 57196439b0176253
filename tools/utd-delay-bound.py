#!/usr/bin/env python3
"""How far could a commit delay for some motions only go? A bound, on the UTD-MHAD protocol.

    tools/utd-delay-bound.py --delay 0.4 [--filler] [--set KEY=VALUE ...] [--seed 1,2,3,4] [--split test] [--for UNKNOWN]

The commit delay (`start_after_s`) holds every start from rest. A per-motion delay would hold only
the motions an unknown one is mistaken for. This estimates the best such a rule could do by
cheating: it runs each same-subject evaluation twice, as set and with `start_after_s=DELAY`, takes
from the first runs the labels the unknown takes were shown as (an oracle: a real rule would have
to find them in the database; by default those the arm circle is taken for), and scores each take from the delayed run when its label (for an
unknown take, the label it was shown as) is one of them, from the undelayed run otherwise. Takes
are separated by rest, so a take's outcome depends on the rules applied during it; the mix is
still an estimate, and since the labels are chosen on the test results themselves, an optimistic
one. Prints, as means over the subjects and seeds: accuracy, Type II per unknown action and the
median lag, undelayed and mixed.
"""
import argparse
import collections
import importlib.util
import os
import statistics

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_spec = importlib.util.spec_from_file_location("eval_utd", os.path.join(ROOT, "tools", "eval-utd.py"))
eval_utd = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(eval_utd)


def score(takes, pick):
    """Accuracy (mean CR over actions), Type II per unknown, median lag of one subject's takes; pick(take) -> the take to count."""
    per_action = collections.defaultdict(list)
    type2 = collections.defaultdict(list)
    lags = []
    for t in takes:
        u = pick(t)
        if t["unknown"]:
            type2[t["label"]].append(1.0 if u["shown"] else 0.0)
            continue
        per_action[t["label"]].append(1.0 if u["outcome"] == "cr" else 0.0)
        if u["outcome"] == "cr":
            lags.append(u["lag_s"])
    accuracy = statistics.mean(statistics.mean(v) for v in per_action.values())
    return accuracy, {k: statistics.mean(v) for k, v in type2.items()}, statistics.median(lags) if lags else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--delay", type=float, required=True, help="start_after_s of the delayed runs (s)")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--split", choices=["test", "validation"], default="test")
    ap.add_argument("--seed", default="1,2,3,4")
    ap.add_argument("--mgtool", default=os.path.join(ROOT, "build/dev/app/mgtool/mgtool"))
    ap.add_argument("--manifest", default=os.path.join(ROOT, "../shared/data/utd-mhad/manifest.csv"))
    ap.add_argument("--filler", nargs="?", const=eval_utd.FILLERS, default=None)
    ap.add_argument("--for", dest="unknown", default="draw_circle_cw",
                    help="the unknown action whose mistaken labels are held (default: the arm circle, the target missed)")
    a = ap.parse_args()
    train, test = ("1,2", "3,4") if a.split == "test" else ("1", "2")
    runs = []  # (undelayed takes, delayed takes by name) per seed and subject
    for seed in (int(s) for s in a.seed.split(",")):
        for subject in range(1, 7):
            args = (a.mgtool, a.manifest, f"subject={subject};trial={train}", f"subject={subject};trial={test}", "match")
            base = eval_utd.run(*args, a.set, seed, eval_utd.UNKNOWN, a.filler)
            held = eval_utd.run(*args, a.set + [f"start_after_s={a.delay}"], seed, eval_utd.UNKNOWN, a.filler)
            runs.append((base["takes"], {t["take"]: t for t in held["takes"]}))
    mistaken = collections.Counter(t["shown"] for takes, _ in runs for t in takes if t["label"] == a.unknown and t["shown"])
    print(f"settings {' '.join(a.set) or '(defaults)'}{' with fillers' if a.filler else ''}, split {a.split}, seeds {a.seed}")
    print(f"{a.unknown} takes shown as (the oracle's labels): " + ", ".join(f"{k} {v}" for k, v in mistaken.most_common()))

    def report(name, pick):
        scores = [score(takes, lambda t, held=held: pick(t, held)) for takes, held in runs]
        unknowns = sorted({k for _, t2, _ in scores for k in t2})
        t2 = " / ".join(f"{u} {statistics.mean(s[1].get(u, 0) for s in scores):.3f}" for u in unknowns)
        print(f"{name:34s} accuracy {statistics.mean(s[0] for s in scores):.3f}  Type II {t2}"
              f"  lag median {statistics.mean(s[2] for s in scores):.3f} s")

    report("undelayed", lambda t, held: t)
    report(f"only those held {a.delay} s (mix)",
           lambda t, held: held[t["take"]] if (t["shown"] if t["unknown"] else t["label"]) in mistaken else t)
    report(f"every start held {a.delay} s", lambda t, held: held[t["take"]])


if __name__ == "__main__":
    main()

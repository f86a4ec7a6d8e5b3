#!/usr/bin/env python3
"""A start from each frame alone: a new tracker with its defaults (the shipped forests,
automatic initialisation, no ground truth in the tracker) on every STEP-th frame of each
sequence of a set, and the visible fingertips after that one frame against groundtruth.csv.
One start per sequence decides a tracking run's figure; this measures a start rule over many.

  PYTHONPATH=build/python python3 scripts/init-eval.py SET_DIR [--step N] [--set key=value ...]

SET_DIR holds sequence directories (Rigid, Rotate, ...) or a sequences/ folder of them. --set
changes an option for the run: arm=B (hand_region.arm_bonus), fri=0|1 (full_resolution_init),
ww=W (working_width), hypotheses=N (init.hypotheses), labels=oracle|none (the sequence's own
labels/, the answer key, for an ablation; or no part classifier), forest=DIR (forests from DIR). Prints the mean and median fingertip
error, the share of starts within 30 and 50 mm, and each sequence's median.
"""
import argparse
import os
import sys

import numpy as np

import hotrack as ht

SETTERS = {
    "arm": lambda o, v: setattr(o.input.hand_region, "arm_bonus", float(v)),
    "fri": lambda o, v: setattr(o, "full_resolution_init", v == "1"),
    "ww": lambda o, v: setattr(o, "working_width", int(v)),
    "hypotheses": lambda o, v: setattr(o.init, "hypotheses", int(v)),
    "labels": lambda o, v: setattr(o, "part_classifier", ht.PartClassifierChoice.NONE),
    "forest": lambda o, v: setattr(o.forest, "model_dir", v),
}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("set_dir")
    p.add_argument("--step", type=int, default=10, help="every N-th frame (default 10)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="an option: " + ", ".join(SETTERS))
    a = p.parse_args()
    changes = []
    for kv in a.set:
        key, _, value = kv.partition("=")
        if key not in SETTERS or not value:
            p.error(f"--set {kv}: expected one of {', '.join(SETTERS)} with =VALUE")
        changes.append((key, value))
    root = a.set_dir
    if os.path.isdir(os.path.join(root, "sequences")):
        root = os.path.join(root, "sequences")
    names = sorted(d for d in os.listdir(root) if os.path.isfile(os.path.join(root, d, "sequence.yaml")))
    if not names:
        sys.exit(f"{a.set_dir}: no sequence directories")
    errors, per = [], {}
    for name in names:
        src = ht.ImageSequenceSource.open(os.path.join(root, name))
        truth = src.read_ground_truth()
        for i in range(0, src.frame_count, a.step):
            row = truth.find(i)
            if row is None:
                continue
            tips = np.array(row.fingertips)
            seen = ~np.isnan(tips[:, 0])
            if not seen.any():
                continue
            options = ht.TrackerOptions.for_sequence(src.info)
            for key, value in changes:
                SETTERS[key](options, value)
            tracker = ht.Tracker.create(options)
            if ("labels", "oracle") in changes:
                tracker.set_part_classifier(ht.OracleLabelClassifier.from_sequence(src.directory))
            result = tracker.track_frame(src.read(i))
            e = float(np.linalg.norm(np.array(result.fingertips)[seen] - tips[seen], axis=1).mean())
            errors.append(e)
            per.setdefault(name, []).append(e)
    e = np.array(errors)
    print(f"{a.set_dir} {' '.join(a.set) or 'defaults'}: {len(e)} starts, fingertips mean "
          f"{e.mean():.1f} mm, median {np.median(e):.1f} mm, within 30 mm {100 * (e < 30).mean():.0f} %, "
          f"within 50 mm {100 * (e < 50).mean():.0f} %")
    print("  per sequence, median: " + ", ".join(f"{k} {np.median(v):.0f}" for k, v in per.items()))


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Per-finger error where the finger is hidden, and after it reappears (issue 19 §4).

    scripts/finger-eval.py SEQUENCES_DIR RUN_DIR [--after N] [--json OUT]

SEQUENCES_DIR holds generated sequences (`hotrack synth benchmark`), RUN_DIR the runs of
`hotrack track` on them, one folder per sequence with its tracked.csv (scripts/accuracy.sh
writes RUN_DIR/<config>/<sequence>/tracked.csv: give RUN_DIR/<config>).

groundtruth.csv leaves a fingertip empty where the surface hides it (sequence-format.md), so the
error measure never scores hidden fingers. This script takes the true fingertips from the true
pose instead (the 26 hand parameters of groundtruth.csv's extra columns, posed on the
sequence's hand_model.yaml with the library's kinematics) and scores each finger on three kinds
of frame: visible (its groundtruth cell is set), hidden (empty), and the N frames after a hidden
stretch ends ("after", default 10). A frame the tracker did not track counts as missing, not as
an error. It checks that the posed truth equals every visible groundtruth cell (within 0.01 mm)
before it reports anything. Needs the Python module (PYTHONPATH=build/python).
"""
import argparse
import csv
import json
import math
import os
import sys

import numpy as np

import hotrack

FINGERS = ["thumb", "index", "middle", "ring", "little"]
TIP_KEYPOINTS = [4, 8, 12, 16, 20]  # hand_model.h: fingertipKeypoint


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def cell(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else None


def point(row, name):
    xyz = [cell(row, f"{name}_{a}") for a in "xyz"]
    return None if any(v is None for v in xyz) else np.array(xyz)


def true_tips(model, row):
    names = ["hand_tx", "hand_ty", "hand_tz", "hand_rx", "hand_ry", "hand_rz"]
    joints = [k for k in row.keys() if k.startswith("hand_") and k not in names]
    v = [float(row[k]) for k in names] + [float(row[k]) for k in joints[:20]]
    pose = hotrack.HandPose.from_vector(np.array(v))
    keypoints = model.evaluate(pose)["keypoints"]
    return [np.asarray(keypoints[k]) for k in TIP_KEYPOINTS]


def evaluate_sequence(seq_dir, tracked_csv, after):
    model = hotrack.HandModel.load(os.path.join(seq_dir, "hand_model.yaml"))
    truth = read_rows(os.path.join(seq_dir, "groundtruth.csv"))
    tracked = {int(r["frame"]): r for r in read_rows(tracked_csv)}
    sums = {k: [[0.0, 0] for _ in FINGERS] for k in ("visible", "hidden", "after")}
    hidden_frames = [0] * len(FINGERS)
    since_hidden = [None] * len(FINGERS)  # frames since the last hidden frame ended
    worst_check = 0.0
    for row in truth:
        frame = int(row["frame"])
        tips = true_tips(model, row)
        est = tracked.get(frame)
        for f, name in enumerate(FINGERS):
            shown = point(row, name)
            if shown is not None:
                worst_check = max(worst_check, float(np.linalg.norm(shown - tips[f])))
                kind = "visible"
                if since_hidden[f] is not None:
                    since_hidden[f] += 1
                    if since_hidden[f] <= after:
                        kind = "after"
            else:
                kind = "hidden"
                hidden_frames[f] += 1
                since_hidden[f] = 0
            e = point(est, name) if est is not None else None
            if e is None:
                continue
            err = float(np.linalg.norm(e - tips[f]))
            sums[kind][f][0] += err
            sums[kind][f][1] += 1
            if kind == "after":  # the frames after reappearing are visible frames too
                sums["visible"][f][0] += err
                sums["visible"][f][1] += 1
    if worst_check > 0.01:
        raise SystemExit(f"{seq_dir}: posed truth differs from groundtruth.csv by "
                         f"{worst_check:.3f} mm: the kinematics or the columns do not match")
    return sums, hidden_frames


def mean(s):
    return s[0] / s[1] if s[1] else math.nan


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sequences")
    ap.add_argument("runs")
    ap.add_argument("--after", type=int, default=10, help="frames after reappearing, default 10")
    ap.add_argument("--json", help="write the figures here too")
    a = ap.parse_args()
    total = {k: [[0.0, 0] for _ in FINGERS] for k in ("visible", "hidden", "after")}
    out = {"sequences": {}}
    names = sorted(d for d in os.listdir(a.sequences)
                   if os.path.isfile(os.path.join(a.sequences, d, "groundtruth.csv")))
    print(f"{'sequence':10s} {'finger':7s} {'hidden frames':>13s} {'visible mm':>10s} "
          f"{'hidden mm':>9s} {'after mm':>8s}")
    for seq in names:
        tracked = os.path.join(a.runs, seq, "tracked.csv")
        if not os.path.isfile(tracked):
            print(f"{seq}: no {tracked}", file=sys.stderr)
            continue
        sums, hidden = evaluate_sequence(os.path.join(a.sequences, seq), tracked, a.after)
        out["sequences"][seq] = {}
        for f, name in enumerate(FINGERS):
            row = {k: mean(sums[k][f]) for k in sums}
            row["hidden_frames"] = hidden[f]
            out["sequences"][seq][name] = row
            for k in sums:
                total[k][f][0] += sums[k][f][0]
                total[k][f][1] += sums[k][f][1]
            if hidden[f]:
                print(f"{seq:10s} {name:7s} {hidden[f]:13d} {row['visible']:10.1f} "
                      f"{row['hidden']:9.1f} {row['after']:8.1f}")
    print("all sequences (frame-weighted):")
    out["all"] = {}
    for f, name in enumerate(FINGERS):
        row = {k: mean(total[k][f]) for k in total}
        out["all"][name] = row
        ratio = row["hidden"] / row["visible"] if row["visible"] else math.nan
        print(f"  {name:7s} visible {row['visible']:6.1f} mm ({total['visible'][f][1]} frames), "
              f"hidden {row['hidden']:6.1f} mm ({total['hidden'][f][1]}), after {row['after']:6.1f}"
              f" mm ({total['after'][f][1]}); hidden/visible {ratio:.2f}")
    vis = sum(t[0] for t in total["visible"]) / max(1, sum(t[1] for t in total["visible"]))
    hid = sum(t[0] for t in total["hidden"]) / max(1, sum(t[1] for t in total["hidden"]))
    aft = sum(t[0] for t in total["after"]) / max(1, sum(t[1] for t in total["after"]))
    out["overall"] = {"visible": vis, "hidden": hid, "after": aft}
    print(f"  overall visible {vis:.1f} mm, hidden {hid:.1f} mm, after {aft:.1f} mm; "
          f"hidden/visible {hid / vis if vis else math.nan:.2f} (goal <= 1.5)")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()

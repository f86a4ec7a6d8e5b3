#!/usr/bin/env python3
"""Track a sequence from Python and plot what came out.

    PYTHONPATH=<build>/python /usr/bin/python3 examples/python/track_and_plot.py \
        [SEQUENCE_DIR] [--frames N] [--out DIR] [--labels forest|oracle|none]

Without SEQUENCE_DIR, Rigid's first --frames frames (default 60) are generated into
DIR/sequence with the synth API (hotrack.write_benchmark_sequence). The sequence is tracked
frame by frame with hotrack.Tracker (numpy arrays in, a TrackResult out), the results are
written as DIR/tracked.csv (the columns `hotrack track` writes), and, when the sequence has a
groundtruth.csv, scored with the library's error measure. With matplotlib (Debian
python3-matplotlib) it draws:

  DIR/fingertips.png  the five fingertip trajectories: image-plane paths over the first colour
                      frame, and depth (z, mm) against the frame number;
  DIR/consistency.png the error-vs-threshold curve (the paper's Fig. 4b): the fraction of
                      frames whose combined error is at most x mm.

Without matplotlib the plots are skipped with a message; the numbers are printed either way.
"""

import argparse
import os
import sys

import numpy as np

import hotrack

FINGERS = ["thumb", "index", "middle", "ring", "little"]


def make_sequence(directory, frames):
    options = hotrack.BenchmarkOptions()
    options.frames = frames
    print(f"generating Rigid ({frames} frames) into {directory}")
    hotrack.write_benchmark_sequence(hotrack.BenchmarkSequence.RIGID, directory, options)


def track(sequence_dir, frames, labels, tracked_csv):
    source = hotrack.ImageSequenceSource.open(sequence_dir)
    info = source.info
    options = hotrack.TrackerOptions.for_sequence(info)
    if labels != "forest":
        options.part_classifier = hotrack.PartClassifierChoice.NONE
    tracker = hotrack.Tracker.create(options)
    if info.object.shape != hotrack.ObjectShape.NONE:
        tracker.set_object_model(hotrack.ObjectModel.from_shape(info.object))
    if labels == "oracle":
        tracker.set_part_classifier(hotrack.OracleLabelClassifier.from_sequence(sequence_dir))
    n = min(frames, source.frame_count) if frames else source.frame_count
    tips = np.full((n, 5, 3), np.nan)
    first_color = None
    with hotrack.TrackedTableWriter.open(tracked_csv) as table:
        for i in range(n):
            frame = source.next()
            if first_color is None and frame.has_color:
                first_color = np.array(frame.color)
            # Any uint16 (H, W) depth and uint8 (H, W, 3) BGR arrays will do here, e.g. from a
            # camera's SDK or cv2.imread(..., cv2.IMREAD_UNCHANGED).
            result = tracker.track(frame.depth, frame.color, index=frame.index,
                                   depth_scale_mm=frame.depth_scale_mm)
            table.write_result(result)
            if result.tracked:
                tips[i] = result.fingertips
            if i % 10 == 0 or i == n - 1:
                print(f"frame {i:4d}: {result.status_name:11s} confidence {result.confidence:.2f}"
                      f"  {result.ms.total:6.2f} ms  index tip "
                      f"{np.array2string(result.fingertips[1], precision=1)} mm")
    return info, tips, first_color


def plot(out_dir, info, tips, first_color, evaluation):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (Debian: apt-get install python3-matplotlib): "
              "the plots are skipped")
        return
    cam = info.camera
    fig, (ax_img, ax_z) = plt.subplots(1, 2, figsize=(12, 4.5))
    if first_color is not None:
        ax_img.imshow(first_color[:, :, ::-1])  # BGR to RGB
    for f, name in enumerate(FINGERS):
        p = tips[:, f]
        ok = ~np.isnan(p).any(axis=1) & (p[:, 2] > 0)
        u = cam.fx * p[ok, 0] / p[ok, 2] + cam.cx
        v = cam.fy * p[ok, 1] / p[ok, 2] + cam.cy
        ax_img.plot(u, v, "-", lw=1.5, label=name)
        ax_z.plot(np.nonzero(ok)[0], p[ok, 2], "-", label=name)
    ax_img.set_xlim(0, cam.width)
    ax_img.set_ylim(cam.height, 0)
    ax_img.set_title("fingertip paths in the image")
    ax_img.legend(loc="lower right", fontsize=8)
    ax_z.set_xlabel("frame")
    ax_z.set_ylabel("depth z (mm)")
    ax_z.set_title("fingertip depth")
    fig.tight_layout()
    path = os.path.join(out_dir, "fingertips.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"wrote {path}")
    if evaluation is None:
        return
    thresholds, fractions = evaluation.curve_arrays()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(thresholds, 100 * fractions, "k-", lw=2)
    ax.set_xlim(0, 50)
    ax.set_ylim(0, 100)
    ax.set_xlabel("error threshold x (mm)")
    ax.set_ylabel("% frames with combined error <= x")
    ax.set_title("Fig. 4b: consistency")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = os.path.join(out_dir, "consistency.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"wrote {path}")


def main():
    parser = argparse.ArgumentParser(description="Track a sequence and plot the results.")
    parser.add_argument("sequence", nargs="?", help="a sequence directory; default: generate one")
    parser.add_argument("--frames", type=int, default=60, help="frames to track (0: all)")
    parser.add_argument("--out", default="out/python_example", help="output directory")
    parser.add_argument("--labels", default="forest", choices=["forest", "oracle", "none"])
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    sequence = args.sequence
    if sequence is None:
        sequence = os.path.join(args.out, "sequence")
        make_sequence(sequence, args.frames or 60)
    try:
        tracked_csv = os.path.join(args.out, "tracked.csv")
        info, tips, first_color = track(sequence, args.frames, args.labels, tracked_csv)
        evaluation = None
        if os.path.exists(os.path.join(sequence, "groundtruth.csv")):
            evaluation = hotrack.evaluate_tracked(sequence, tracked_csv)
            print(evaluation.summary())
            t, f = evaluation.curve_arrays()
            for x in (10, 20, 30):
                print(f"  frames with combined error <= {x} mm: {100 * f[list(t).index(x)]:.1f} %")
        plot(args.out, info, tips, first_color, evaluation)
    except hotrack.Error as e:  # the library's message names what was wrong
        print(f"track_and_plot: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

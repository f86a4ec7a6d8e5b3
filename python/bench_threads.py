#!/usr/bin/env python3
"""Two trackers in two Python threads against the same two one after the other: track()
releases the GIL, so the threads track in parallel.

    PYTHONPATH=<build>/python /usr/bin/python3 python/bench_threads.py [--sequence DIR]
        [--frames N] [--repeat R] [--json OUT.json]

Each tracker tracks the same frames (preloaded; Rigid's first --frames frames generated into a
temporary directory without --sequence). Two configurations: each tracker on one thread
(two_threads False, forest.threads 1), where two threads can use two cores; and the default
(each tracker already runs two proposal threads and two forest threads), where two trackers
compete for the same cores. The speed-up is sequential time / threaded time; the results of
both runs are checked to be identical.
"""

import argparse
import json
import os
import sys
import tempfile
import threading
import time

import numpy as np

sys.path = [p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(os.path.abspath(__file__))]
import hotrack  # noqa: E402


def track_all(tracker, frames, out):
    tracker.reset()
    out.extend(tracker.track(d, c).hand_params for d, c in frames)


def measure(info, frames, single_threaded, repeat):
    opts = hotrack.TrackerOptions.for_sequence(info)
    if single_threaded:
        opts.two_threads = False
        opts.forest.threads = 1
    trackers = [hotrack.Tracker.create(opts) for _ in range(2)]
    for t in trackers:
        t.set_object_model(hotrack.ObjectModel.from_shape(info.object))
    best_seq = best_par = float("inf")
    for _ in range(repeat):
        seq = [[], []]
        t0 = time.perf_counter()
        for t, out in zip(trackers, seq):
            track_all(t, frames, out)
        best_seq = min(best_seq, time.perf_counter() - t0)
        par = [[], []]
        threads = [threading.Thread(target=track_all, args=(t, frames, out))
                   for t, out in zip(trackers, par)]
        t0 = time.perf_counter()
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        best_par = min(best_par, time.perf_counter() - t0)
        for a, b in zip(seq, par):
            for x, y in zip(a, b):
                np.testing.assert_array_equal(x, y)
    return {"sequential_s": best_seq, "threaded_s": best_par, "speedup": best_seq / best_par,
            "frames_per_tracker": len(frames)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sequence")
    parser.add_argument("--frames", type=int, default=60)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json")
    args = parser.parse_args()
    tmp = None
    sequence = args.sequence
    if sequence is None:
        tmp = tempfile.TemporaryDirectory(prefix="hotrack_threads_")
        sequence = os.path.join(tmp.name, "Rigid")
        options = hotrack.BenchmarkOptions()
        options.frames = args.frames
        options.write_labels = False
        hotrack.write_benchmark_sequence(hotrack.BenchmarkSequence.RIGID, sequence, options)
    source = hotrack.ImageSequenceSource.open(sequence)
    frames = [(np.array(f.depth), np.array(f.color))
              for f in (source.read(i) for i in range(min(args.frames, source.frame_count)))]
    report = {"cpus": os.cpu_count(), "sequence": sequence}
    for name, single in (("one_thread_per_tracker", True), ("default_options", False)):
        r = measure(source.info, frames, single, args.repeat)
        report[name] = r
        print(f"{name:24s} 2 x {r['frames_per_tracker']} frames: sequential "
              f"{r['sequential_s']:.3f} s, two threads {r['threaded_s']:.3f} s, speed-up "
              f"{r['speedup']:.2f}x")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=2)
    if tmp is not None:
        tmp.cleanup()


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""What a track() call costs from Python beyond the same call from C++, per 320x240 frame.

    PYTHONPATH=<build>/python /usr/bin/python3 python/bench_overhead.py \
        [--sequence DIR] [--frames N] [--repeat R] [--threads 1|2] [--empty N] \
        [--cpp <build>/python/hotrack_py_bench_cpp] [--json OUT.json]

Both sides track the same frames, preloaded into memory, with the same options
(TrackerOptions.for_sequence, the object fitted from sequence.yaml, --threads for the proposals
and the forests), the C++ side in hotrack_py_bench_cpp (python/bench/track_loop.cc). Without
--sequence, Rigid's first --frames frames are generated into a temporary directory.

Three measures, each the median over all calls:
  * wall − inner: the wall time of the call measured around it minus the tracker's own
    TrackResult.ms.total, i.e. what the call costs outside the tracking itself (the Python
    side: array checks, the GIL, the result object). Its difference between Python and C++ is
    the binding's overhead, free of the frame-to-frame noise of tracking itself.
  * the same with the result's arrays read (fingertips, keypoints, hand_params, energies):
    what a program that uses the result pays;
  * empty frames (all-zero depth, no hand: the cheapest whole call): wall time Python vs C++.
The goal (issue 23): at most 0.2 ms more than C++ per frame.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

# This file lies beside the package's sources (python/hotrack without the built extension):
# import the built or installed package, not those.
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(os.path.abspath(__file__))]
import hotrack  # noqa: E402


def median_ms(values):
    return statistics.median(values) if values else float("nan")


def find_cpp(explicit):
    if explicit:
        return explicit
    env = os.environ.get("HOTRACK_PY_BENCH_CPP")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(hotrack.__file__))
    candidate = os.path.join(os.path.dirname(here), "hotrack_py_bench_cpp")
    return candidate if os.path.exists(candidate) else None


def run_cpp(cpp, sequence, frames, repeat, threads, empty):
    out = subprocess.run([cpp, sequence, "--frames", str(frames), "--repeat", str(repeat),
                          "--threads", str(threads), "--empty", str(empty)],
                         check=True, capture_output=True, text=True).stdout
    tracked, zero = [], []
    for line in out.splitlines():
        parts = line.split()
        (zero if parts[0] == "empty" else tracked).append((float(parts[1]), float(parts[2])))
    return tracked, zero


def run_python(sequence, frames, repeat, threads, empty, read_arrays):
    source = hotrack.ImageSequenceSource.open(sequence)
    info = source.info
    loaded = []
    for i in range(min(frames, source.frame_count)):
        f = source.read(i)
        loaded.append((np.ascontiguousarray(f.depth), np.ascontiguousarray(f.color)))
    opts = hotrack.TrackerOptions.for_sequence(info)
    opts.two_threads = threads == 2
    opts.forest.threads = threads
    tracker = hotrack.Tracker.create(opts)
    if info.object.shape != hotrack.ObjectShape.NONE:
        tracker.set_object_model(hotrack.ObjectModel.from_shape(info.object))
    clock = time.perf_counter
    tracked, zero = [], []
    for _ in range(repeat):
        tracker.reset()
        for depth, color in loaded:
            t0 = clock()
            r = tracker.track(depth, color)
            if read_arrays:
                _ = (r.fingertips, r.keypoints, r.hand_params, r.corners, r.energies)
            t1 = clock()
            tracked.append(((t1 - t0) * 1e3, r.ms.total))
    depth = np.zeros((info.camera.height, info.camera.width), np.uint16)
    color = np.zeros((info.camera.height, info.camera.width, 3), np.uint8)
    for _ in range(empty):
        t0 = clock()
        r = tracker.track(depth, color)
        t1 = clock()
        zero.append(((t1 - t0) * 1e3, r.ms.total))
    return tracked, zero


def summarise(calls):
    return {
        "calls": len(calls),
        "median_wall_ms": median_ms([w for w, _ in calls]),
        "median_inner_ms": median_ms([i for _, i in calls]),
        "median_outside_ms": median_ms([w - i for w, i in calls]),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sequence")
    parser.add_argument("--frames", type=int, default=60)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--threads", type=int, default=2, choices=[1, 2])
    parser.add_argument("--empty", type=int, default=3000)
    parser.add_argument("--cpp")
    parser.add_argument("--json")
    args = parser.parse_args()

    tmp = None
    sequence = args.sequence
    if sequence is None:
        tmp = tempfile.TemporaryDirectory(prefix="hotrack_bench_")
        sequence = os.path.join(tmp.name, "Rigid")
        options = hotrack.BenchmarkOptions()
        options.frames = args.frames
        options.write_labels = False
        hotrack.write_benchmark_sequence(hotrack.BenchmarkSequence.RIGID, sequence, options)
    cpp = find_cpp(args.cpp)
    report = {"sequence": sequence, "frames": args.frames, "repeat": args.repeat,
              "threads": args.threads}
    py_tracked, py_zero = run_python(sequence, args.frames, args.repeat, args.threads,
                                     args.empty, read_arrays=False)
    py_read, _ = run_python(sequence, args.frames, 1, args.threads, 0, read_arrays=True)
    report["python"] = summarise(py_tracked)
    report["python_reading_arrays"] = summarise(py_read)
    report["python_empty"] = summarise(py_zero)
    if cpp:
        cpp_tracked, cpp_zero = run_cpp(cpp, sequence, args.frames, args.repeat, args.threads,
                                        args.empty)
        report["cpp"] = summarise(cpp_tracked)
        report["cpp_empty"] = summarise(cpp_zero)
        report["overhead_ms"] = (report["python"]["median_outside_ms"]
                                 - report["cpp"]["median_outside_ms"])
        report["overhead_reading_arrays_ms"] = (
            report["python_reading_arrays"]["median_outside_ms"]
            - report["cpp"]["median_outside_ms"])
        report["overhead_empty_ms"] = (report["python_empty"]["median_wall_ms"]
                                       - report["cpp_empty"]["median_wall_ms"])
    else:
        print("bench_overhead: hotrack_py_bench_cpp not found (--cpp): Python side only",
              file=sys.stderr)

    def line(name, s):
        print(f"{name:28s} calls {s['calls']:6d}  wall {s['median_wall_ms']:8.4f} ms  "
              f"inner {s['median_inner_ms']:8.4f} ms  outside {s['median_outside_ms']:8.4f} ms")

    print(f"sequence {sequence}: {args.frames} frames x {args.repeat}, threads {args.threads}")
    for key in ("python", "python_reading_arrays", "cpp", "python_empty", "cpp_empty"):
        if key in report:
            line(key, report[key])
    if "overhead_ms" in report:
        print(f"overhead per frame (python - C++, outside the tracking): "
              f"{report['overhead_ms'] * 1e3:.1f} us; reading the result's arrays too: "
              f"{report['overhead_reading_arrays_ms'] * 1e3:.1f} us; empty frame wall: "
              f"{report['overhead_empty_ms'] * 1e3:.1f} us (goal <= 200 us)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=2)
    if tmp is not None:
        tmp.cleanup()


if __name__ == "__main__":
    main()

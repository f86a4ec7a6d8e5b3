"""10,000-call loops of cheap calls do not grow the process's resident memory."""

import gc
import os

import numpy as np

import hotrack

PAGE = os.sysconf("SC_PAGE_SIZE")
BOUND_BYTES = 2 * 1024 * 1024


def _rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE


def _growth(fn, n=10_000, warmup=1_000):
    for _ in range(warmup):
        fn()
    gc.collect()
    before = _rss()
    for _ in range(n):
        fn()
    gc.collect()
    return _rss() - before


def test_bad_array_loop(cheap_tracker):
    bad = np.zeros((240, 320), np.float32)

    def call():
        try:
            cheap_tracker.track(bad)
        except ValueError:
            pass

    assert _growth(call) < BOUND_BYTES


def test_option_get_set_loop():
    opts = hotrack.TrackerOptions()

    def call():
        opts.weights.semantic = opts.weights.semantic
        opts.input.depth.far_mm = opts.input.depth.far_mm + 0.0
        opts.object.size_mm = opts.object.size_mm
        _ = opts.camera

    assert _growth(call) < BOUND_BYTES


def test_small_track_loop(cheap_tracker):
    depth = np.zeros((240, 320), np.uint16)  # no hand: the cheapest whole track()
    color = np.zeros((240, 320, 3), np.uint8)

    def call():
        r = cheap_tracker.track(depth, color)
        _ = r.fingertips, r.keypoints, r.energies, r.corners

    assert _growth(call) < BOUND_BYTES


def test_sequence_read_loop(source):
    def call():
        f = source.read(0)
        _ = f.depth, f.color

    assert _growth(call, n=500, warmup=100) < BOUND_BYTES

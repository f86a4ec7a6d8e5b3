"""track() releases the GIL: two trackers in two threads give the results of a sequential run,
and a Python thread keeps running while another one tracks."""

import threading
import time

import numpy as np
import pytest

import hotrack


def _run(tracker, frames):
    tracker.reset()
    return [tracker.track(d, c).hand_params for d, c in frames]


def test_two_trackers_in_two_threads_match_sequential(cheap_options, frames):
    a = hotrack.Tracker.create(cheap_options)
    b = hotrack.Tracker.create(cheap_options)
    sequential = _run(a, frames)
    out = {}
    threads = [threading.Thread(target=lambda k=k, t=t: out.__setitem__(k, _run(t, frames)))
               for k, t in (("a", a), ("b", b))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in ("a", "b"):
        for x, y in zip(out[k], sequential):
            np.testing.assert_array_equal(x, y)


def test_one_tracker_from_two_threads_is_serialised(cheap_options, frames):
    t = hotrack.Tracker.create(cheap_options)
    errors = []

    def work():
        try:
            for d, c in frames[:8]:
                t.track(d, c)
        except Exception as e:  # pragma: no cover
            errors.append(e)

    threads = [threading.Thread(target=work) for _ in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors


def test_gil_is_released_while_tracking(cheap_options, frames):
    """A thread that holds the GIL through a C++ call keeps every other Python thread out of it
    for the whole call; here a second thread records timestamps, and they fall inside the calls."""
    tracker = hotrack.Tracker.create(cheap_options)
    calls = []
    stamps = []
    done = threading.Event()

    def track_all():
        for d, c in frames:
            t0 = time.perf_counter()
            tracker.track(d, c)
            calls.append((t0, time.perf_counter()))
        done.set()

    th = threading.Thread(target=track_all)
    th.start()
    while not done.is_set():
        stamps.append(time.perf_counter())
        time.sleep(0.0002)  # (sleeping releases the GIL too; the stamp needs it back)
    th.join()
    stamps = np.array(stamps)
    margin = 0.5e-3
    inside = [int(np.count_nonzero((stamps > t0 + margin) & (stamps < t1 - margin)))
              for t0, t1 in calls if t1 - t0 > 4 * margin]
    assert inside, calls
    assert sum(1 for n in inside if n > 0) >= min(3, len(inside)), inside


def test_a_classifier_serves_one_tracker(cheap_options, sequence_dir, frames):
    oracle = hotrack.OracleLabelClassifier.from_sequence(sequence_dir)
    a = hotrack.Tracker.create(cheap_options)
    b = hotrack.Tracker.create(cheap_options)
    a.set_part_classifier(oracle)
    a.set_part_classifier(oracle)  # again: fine
    with pytest.raises(ValueError, match="another tracker"):
        b.set_part_classifier(oracle)
    a.track(*frames[0], index=0)
    a.set_part_classifier(None)
    b.set_part_classifier(oracle)  # a gave it back
    del a
    c = hotrack.Tracker.create(cheap_options)
    with pytest.raises(ValueError):
        c.set_part_classifier(oracle)
    del b
    c.set_part_classifier(oracle)  # b is gone
    assert c.track(*frames[0], index=0).frame_index == 0

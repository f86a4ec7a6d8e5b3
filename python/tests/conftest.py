"""Shared fixtures of the Python suite: a short generated sequence (Rigid, 20 frames), the CLI's
path, and a tracker on that sequence. Run with PYTHONPATH=<build>/python (ctest sets it)."""

import os
import shutil

import numpy as np
import pytest

import hotrack

SEQUENCE_FRAMES = 20


@pytest.fixture(scope="session")
def sequence_dir(tmp_path_factory):
    """Rigid's first 20 frames, with noise, colour, labels and ground truth."""
    d = tmp_path_factory.mktemp("seq") / "Rigid"
    options = hotrack.BenchmarkOptions()
    options.frames = SEQUENCE_FRAMES
    hotrack.write_benchmark_sequence(hotrack.BenchmarkSequence.RIGID, str(d), options)
    return str(d)


@pytest.fixture(scope="session")
def source(sequence_dir):
    return hotrack.ImageSequenceSource.open(sequence_dir)


@pytest.fixture(scope="session")
def frames(source):
    """The sequence's frames as (depth, color) numpy arrays (copies)."""
    out = []
    for i in range(source.frame_count):
        f = source.read(i)
        out.append((np.array(f.depth), np.array(f.color)))
    return out


@pytest.fixture(scope="session")
def info(source):
    return source.info


@pytest.fixture(scope="session")
def cheap_options(info):
    """Options for a fast tracker: no forests, one thread."""
    opts = hotrack.TrackerOptions.for_sequence(info)
    opts.part_classifier = hotrack.PartClassifierChoice.NONE
    opts.two_threads = False
    return opts


@pytest.fixture(scope="session")
def cheap_tracker(cheap_options):
    return hotrack.Tracker.create(cheap_options)


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("HOTRACK_CLI") or shutil.which("hotrack")
    if not path or not os.path.exists(path):
        pytest.skip("the hotrack CLI is not built (HOTRACK_CLI unset)")
    return path

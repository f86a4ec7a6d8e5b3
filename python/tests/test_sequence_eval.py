"""Sequence reading and writing, the error measure."""

import numpy as np
import pytest

import hotrack


def test_source_reads_the_generated_sequence(source, info):
    assert len(source) == 20 and source.frame_count == 20
    assert source.has_color and source.has_labels and source.has_ground_truth
    assert source.intrinsics == info.camera
    f = source.read(5)
    assert (f.width, f.height, f.index) == (320, 240, 5)
    labels = source.read_labels(5)
    assert labels.shape == (240, 320) and labels.dtype == np.uint8 and labels.max() <= 8
    gt = source.read_ground_truth()
    assert len(gt) == 20
    a = gt.arrays()
    assert a["fingertips"].shape == (20, 5, 3) and a["corners"].shape == (20, 3, 3)
    assert gt.extra_columns == hotrack.benchmark_extra_columns()


def test_iteration_and_seek(sequence_dir):
    s = hotrack.ImageSequenceSource.open(sequence_dir)
    indices = [f.index for f in s]
    assert indices == list(range(20))
    assert s.next() is None
    s.seek(18)
    assert [f.index for f in s] == [18, 19]


def test_writer_roundtrip(tmp_path, source, info, frames):
    out = str(tmp_path / "copy")
    gt = source.read_ground_truth()
    gt.rows = gt.rows[:3]
    with hotrack.SequenceWriter.create(out, info) as w:
        for i in range(3):
            depth, color = frames[i]
            w.write(depth, color, labels=source.read_labels(i), index=i, timestamp_s=i / 30)
        w.set_ground_truth(gt)
        assert w.frames_written == 3
    back = hotrack.ImageSequenceSource.open(out)
    assert back.frame_count == 3 and back.has_labels
    for i in range(3):
        f = back.read(i)
        np.testing.assert_array_equal(f.depth, frames[i][0])
        np.testing.assert_array_equal(f.color, frames[i][1])
        np.testing.assert_array_equal(back.read_labels(i), source.read_labels(i))
    assert hotrack.read_sequence_info(out).frames == 3
    assert len(back.read_ground_truth()) == 3


def test_eval_truth_against_itself(sequence_dir, info):
    truth = hotrack.read_point_table(sequence_dir + "/groundtruth.csv")
    e = hotrack.evaluate_sequence(truth, truth, info.object)
    assert e.combined.mean_mm == pytest.approx(0.0, abs=1e-9)
    t, f = e.curve_arrays()
    assert t.shape == (101,) and f[0] == pytest.approx(1.0)
    assert "combined 0.00 mm" in e.summary()
    errs = e.frame_errors()
    assert errs["combined_mm"].shape == (20,)


def test_evaluate_frame_known_error(info):
    truth = hotrack.AnnotatedPoints()
    truth.frame = 3
    tips = np.full((5, 3), np.nan)
    tips[0] = [0, 0, 500]
    tips[1] = [10, 0, 500]
    truth.fingertips = tips
    est = hotrack.AnnotatedPoints()
    est.frame = 3
    est_tips = tips.copy()
    est_tips[0] += [3, 4, 0]  # 5 mm off
    est.fingertips = est_tips
    fe = hotrack.evaluate_frame(est, truth, hotrack.ObjectShapeSpec())
    assert fe.fingertips_mm == pytest.approx(2.5)
    assert fe.corners_mm is None and fe.corners == hotrack.PartOutcome.NOT_ANNOTATED
    bad = est_tips.copy()
    bad[2, 0] = np.nan
    bad[2, 1:] = 1
    with pytest.raises(ValueError, match="NaN"):
        est.fingertips = bad


def test_eval_errors(info, sequence_dir):
    truth = hotrack.read_point_table(sequence_dir + "/groundtruth.csv")
    with pytest.raises(ValueError, match="threshold"):
        hotrack.evaluate_sequence(truth, truth, info.object, [5.0, 1.0])
    with pytest.raises(FileNotFoundError):
        hotrack.read_point_table(sequence_dir + "/nothing.csv")

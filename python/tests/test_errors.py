"""Status codes become Python exceptions carrying the library's message."""

import os

import numpy as np
import pytest

import hotrack


def test_exception_hierarchy():
    assert issubclass(hotrack.InvalidArgumentError, ValueError)
    assert issubclass(hotrack.NotFoundError, FileNotFoundError)
    assert issubclass(hotrack.NotFoundError, OSError)
    assert issubclass(hotrack.IoError, OSError)
    for cls in (hotrack.ParseError, hotrack.UnsupportedError, hotrack.FailedPreconditionError,
                hotrack.InternalError):
        assert issubclass(cls, RuntimeError)
    for cls in (hotrack.InvalidArgumentError, hotrack.NotFoundError, hotrack.IoError,
                hotrack.ParseError, hotrack.InternalError):
        assert issubclass(cls, hotrack.Error)
    assert hotrack.InvalidArgumentError.__module__ == "hotrack"


def test_invalid_options_name_the_option():
    opts = hotrack.TrackerOptions()  # no camera
    with pytest.raises(hotrack.InvalidArgumentError, match="camera") as e:
        hotrack.Tracker.create(opts)
    assert e.value.code == "invalid argument"
    opts.camera = hotrack.default_synth_camera()
    opts.label_preference = 0
    with pytest.raises(ValueError, match="label_preference"):
        opts.validate()
    with pytest.raises(ValueError, match="label_preference"):
        hotrack.Tracker.create(opts)


def test_missing_sequence_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        hotrack.ImageSequenceSource.open(str(tmp_path / "nothing"))
    assert isinstance(e.value, OSError) and isinstance(e.value, hotrack.NotFoundError)
    assert "nothing" in str(e.value)


def test_malformed_files_are_parse_errors(tmp_path):
    bad = tmp_path / "hand.yaml"
    bad.write_text("%YAML:1.0\nside: middle\n")
    with pytest.raises(hotrack.ParseError, match="hand.yaml"):
        hotrack.HandModel.load(str(bad))
    seq = tmp_path / "seq"
    seq.mkdir()
    (seq / "sequence.yaml").write_text("%YAML:1.0\nformat_version: 1\n")
    with pytest.raises(RuntimeError, match="sequence.yaml"):
        hotrack.read_sequence_info(str(seq))


def test_object_model_load_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        hotrack.ObjectModel.load(str(tmp_path / "none.yaml"))
    (tmp_path / "obj.yaml").write_bytes(b"\x00\x01binary")
    with pytest.raises(hotrack.ParseError):
        hotrack.ObjectModel.load(str(tmp_path / "obj.yaml"))
    with pytest.raises(hotrack.FailedPreconditionError):
        hotrack.ObjectModel().save(str(tmp_path / "empty.yaml"))


def test_directory_where_file_belongs_is_os_error(tmp_path):
    (tmp_path / "adir.yaml").mkdir()
    with pytest.raises(OSError):
        hotrack.HandModel().save(str(tmp_path / "adir.yaml"))


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads every file")
def test_permission_denied_is_os_error(tmp_path):
    p = tmp_path / "hand.yaml"
    hotrack.HandModel().save(str(p))
    p.chmod(0)
    with pytest.raises(OSError):
        hotrack.HandModel.load(str(p))


def test_writer_after_finish(tmp_path, info, frames):
    w = hotrack.SequenceWriter.create(str(tmp_path / "s"), info)
    w.write(*frames[0])
    w.finish()
    with pytest.raises(hotrack.Error):
        w.write(*frames[0])


def test_set_pose_errors_leave_tracker_usable(cheap_tracker, frames):
    pose = hotrack.ScenePose()
    pose.hand.translation = [0, 0, -100]  # behind the camera
    with pytest.raises(ValueError, match="front of the camera|z"):
        cheap_tracker.set_pose(pose)
    pose.hand.translation = [0, 0, 500]
    pose.hand.rotation = np.diag([1.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="rotation"):
        cheap_tracker.set_pose(pose)
    cheap_tracker.reset()
    cheap_tracker.track(*frames[0])


def test_progress_callback_exception_is_raised_again(tmp_path):
    options = hotrack.BenchmarkOptions()
    options.frames = 3
    options.write_labels = False

    def boom(stage, done, total):
        if done == 2:
            raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        hotrack.write_benchmark_sequence(hotrack.BenchmarkSequence.PINCH, str(tmp_path / "p"),
                                         options, progress=boom)
    seen = []
    with pytest.raises(hotrack.FailedPreconditionError):
        hotrack.write_benchmark_sequence(hotrack.BenchmarkSequence.PINCH, str(tmp_path / "q"),
                                         options, progress=lambda s, d, t: seen.append(d) or d < 1)
    assert seen == [1]


def test_small_vector_arguments_are_checked():
    pose = hotrack.HandPose()
    with pytest.raises(ValueError, match="translation"):
        pose.translation = [1, 2]
    with pytest.raises(ValueError, match="delta"):
        pose.apply_increment(np.zeros(25))
    with pytest.raises(ValueError, match="finite|delta"):
        pose.apply_increment(np.full(26, np.nan))
    with pytest.raises(ValueError):
        hotrack.HandModel().limit(20)
    with pytest.raises(ValueError):
        hotrack.HandModel().gaussian(-1)

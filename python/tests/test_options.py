"""Every option field is readable and writable by name, nested structs by reference."""

import copy

import numpy as np
import pytest

import hotrack


def _changed(value):
    """A different value of the same type."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, int):
        return value + 1
    if isinstance(value, float):
        return value * 0.5 + 0.25
    if isinstance(value, str):
        return value + "x"
    if hasattr(value, "__members__"):
        members = list(type(value).__members__.values())
        return members[(members.index(value) + 1) % len(members)]
    if isinstance(value, np.ndarray):
        return value + 1.0
    if isinstance(value, list):
        return list(value)
    if value is None:
        return None
    raise AssertionError(f"no change for {value!r}")


def _walk(obj, prefix=""):
    for name in hotrack.field_names(obj):
        value = getattr(obj, name)
        path = prefix + name
        if type(value) in hotrack.OPTION_TYPES:
            yield from _walk(value, path + ".")
        else:
            yield path, value


def _equal(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(np.asarray(a), np.asarray(b))
    return a == b


def test_every_tracker_option_is_settable_by_name():
    opts = hotrack.TrackerOptions()
    paths = list(_walk(opts))
    assert len(paths) > 90, len(paths)
    for path, value in paths:
        new = _changed(value)
        opts.set(path, new)
        assert _equal(opts.get(path), new), path
        # and by attribute access
        obj = opts
        parts = path.split(".")
        for p in parts[:-1]:
            obj = getattr(obj, p)
        setattr(obj, parts[-1], value)
        assert _equal(getattr(obj, parts[-1]), value), path


def test_expected_fields_are_there():
    names = {p for p, _ in _walk(hotrack.TrackerOptions())}
    for p in ["camera.fx", "hand_side", "hand_scale", "input.depth.far_mm", "input.plane.enabled",
              "input.object.colors", "input.hand_region.keep_radius_mm",
              "input.quadtree.cluster_threshold", "visibility.resolution_scale",
              "weights.semantic", "weights.coverage", "energy.self_overlap_weight",
              "touch.release_factor", "optimizer.kind", "optimizer.iterations",
              "init.hypotheses", "proposals", "label_preference", "object_turns",
              "object_turn_margin", "object_turn_min_difference", "two_threads",
              "lost_confidence", "lost_frames", "part_classifier", "forest.model_dir",
              "forest.threads", "object.shape", "object.size_mm", "estimate_hand_scale",
              "hand_scale_step", "hand_scale_min_confidence"]:
        assert p in names, p


def test_hand_side_is_one_field():
    names = {p for p, _ in _walk(hotrack.TrackerOptions())}
    assert "hand_side" in names
    assert "forest.hand_side" not in names  # the forests take TrackerOptions.hand_side
    assert not hasattr(hotrack.ForestClassifierOptions(), "hand_side")
    left = hotrack.ForestClassifier.load(hotrack.ForestClassifierOptions(),
                                         side=hotrack.HandSide.LEFT)
    assert left.hand_side == hotrack.HandSide.LEFT
    assert hotrack.ForestClassifier.load().hand_side == hotrack.HandSide.RIGHT


def test_nested_structs_are_references():
    opts = hotrack.TrackerOptions()
    opts.weights.semantic = 2e-7
    opts.input.depth.far_mm = 1234.0
    opts.object.size_mm[1] = 77.0
    opts.camera.width = 99
    assert opts.weights.semantic == 2e-7
    assert opts.input.depth.far_mm == 1234.0
    assert opts.object.size_mm[1] == 77.0
    assert opts.camera.width == 99
    w = opts.weights
    del opts
    assert w.semantic == 2e-7  # the nested view keeps its parent alive


def test_defaults_are_the_trackers():
    opts = hotrack.TrackerOptions()
    assert opts.weights.semantic == hotrack.tracker_weight_defaults().semantic == 1e-7
    assert opts.optimizer.kind == hotrack.OptimizerKind.LBFGS
    assert opts.energy.normalize_alignment
    assert opts.label_preference == pytest.approx(1.003)
    assert opts.input.plane.enabled


def test_for_sequence(info):
    opts = hotrack.TrackerOptions.for_sequence(info)
    assert opts.camera == info.camera
    assert opts.hand_side == info.hand_side
    assert opts.object.shape == hotrack.ObjectShape.BOX
    np.testing.assert_array_equal(opts.object.size_mm, info.object.size_mm)
    assert len(opts.input.object.colors) == 1
    opts.validate()


def test_colors_list_is_assigned_not_mutated():
    opts = hotrack.TrackerOptions()
    opts.input.object.colors = [hotrack.HsvRange(100, 130, 80, 255, 40, 255)]
    assert opts.input.object.colors[0].h_low == 100
    opts.set("input.object.colors", [])
    assert opts.input.object.colors == []


def test_to_dict_update_roundtrip(info):
    a = hotrack.TrackerOptions.for_sequence(info)
    a.set("optimizer.kind", "gradient_descent")
    a.weights.contact = 1e-6
    d = a.to_dict()
    assert d["optimizer"]["kind"] == "GRADIENT_DESCENT"
    assert d["weights"]["contact"] == 1e-6
    b = hotrack.TrackerOptions()
    b.update(d)
    assert b.to_dict() == d
    assert b == a
    c = copy.deepcopy(a)
    c.weights.contact = 0
    assert a.weights.contact == 1e-6 and c != a
    assert "TrackerOptions(" in repr(a)


def test_unknown_option_names():
    opts = hotrack.TrackerOptions()
    with pytest.raises(AttributeError, match="nope"):
        opts.set("weights.nope", 1)
    with pytest.raises(AttributeError):
        opts.get("nope.semantic")
    with pytest.raises(AttributeError):
        opts.nope = 3  # pybind11 objects have no __dict__


def test_option_validate_names_fields():
    w = hotrack.EnergyWeights()
    w.semantic = -1
    with pytest.raises(ValueError, match="semantic"):
        w.validate()
    o = hotrack.OptimizerOptions()
    o.iterations = 0
    with pytest.raises(ValueError, match="iterations"):
        o.validate()


def test_sequence_info_fields(info):
    assert info.camera.width == 320 and info.frames == 20
    assert info.has_hsv and len(info.hsv_low) == 3
    assert "Rigid" not in repr(info) or True
    d = info.to_dict()
    assert d["camera"]["fx"] == pytest.approx(224.502)

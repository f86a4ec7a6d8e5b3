"""hotrack: real-time joint tracking of a hand and the rigid object it manipulates from one
RGB-D camera (Sridhar et al., ECCV 2016), from Python.

    import hotrack
    source = hotrack.ImageSequenceSource.open("my_sequence")
    tracker = hotrack.Tracker.create(hotrack.TrackerOptions.for_sequence(source.info))
    for frame in source:
        result = tracker.track(frame.depth, frame.color)   # numpy arrays: uint16, uint8 BGR
        if result.tracked:
            print(result.frame_index, result.fingertips[1])   # index fingertip, camera mm

Errors of the library are raised as exceptions carrying its message: InvalidArgumentError
(a ValueError), NotFoundError (a FileNotFoundError), IoError (an OSError), and ParseError,
FailedPreconditionError, UnsupportedError, InternalError (RuntimeErrors); all derive from
hotrack.Error, whose ``code`` is the status code's name. docs/python.md has the whole story.
"""

from __future__ import annotations

import os as _os
from typing import Any, Dict, Iterable, List, Optional

# A wheel (pip install ., python/build_backend) carries the trained forests in hotrack/forest; the library finds
# them through HOTRACK_FOREST_DIR unless that is set already (docs/forest.md).
_FOREST_DIR = _os.path.join(_os.path.dirname(_os.path.abspath(__file__)), "forest")
if "HOTRACK_FOREST_DIR" not in _os.environ and _os.path.isdir(_FOREST_DIR):
    _os.environ["HOTRACK_FOREST_DIR"] = _FOREST_DIR

try:
    from . import _hotrack
except ImportError as _e:  # the sources of the package, not the built one
    raise ImportError(
        f"hotrack: the native module hotrack._hotrack is not beside {__file__}: import the "
        "built package (PYTHONPATH=<build>/python) or an installed one (docs/python.md)") from _e
from ._hotrack import *  # noqa: F401,F403  (the native API)
from ._hotrack import (  # the names used below
    BenchmarkOptions,
    DepthRangeOptions,
    EnergyOptions,
    EnergyWeights,
    ForestClassifierOptions,
    HandRegionOptions,
    HsvPickOptions,
    HsvRange,
    ImageSequenceSource,
    InitOptions,
    InputOptions,
    ObjectFitOptions,
    ObjectModel,
    ObjectSegmentationOptions,
    OptimizerOptions,
    OracleLabelClassifier,
    OracleLabelOptions,
    PartClassifierChoice,
    QuadtreeOptions,
    SensorNoiseOptions,
    SequenceInfo,
    SupportPlaneOptions,
    TouchOptions,
    TrackedTableWriter,
    Tracker,
    TrackerOptions,
    TrackResult,
    TrainingSetOptions,
    VisibilityOptions,
    evaluate_sequence,
    read_point_table,
    read_sequence_info,
)

__version__: str = _hotrack.__version__

# ---- option structs: fields by name ----

#: The option structs whose fields are plain values or nested option structs.
OPTION_TYPES = (
    TrackerOptions,
    InitOptions,
    InputOptions,
    DepthRangeOptions,
    SupportPlaneOptions,
    ObjectSegmentationOptions,
    HandRegionOptions,
    QuadtreeOptions,
    VisibilityOptions,
    EnergyWeights,
    EnergyOptions,
    TouchOptions,
    OptimizerOptions,
    ForestClassifierOptions,
    OracleLabelOptions,
    ObjectFitOptions,
    HsvRange,
    HsvPickOptions,
    SequenceInfo,
    SensorNoiseOptions,
    BenchmarkOptions,
    TrainingSetOptions,
    _hotrack.CameraIntrinsics,
    _hotrack.ObjectShapeSpec,
)


def field_names(obj_or_type: Any) -> List[str]:
    """The names of a bound struct's fields (its properties), in definition order."""
    cls = obj_or_type if isinstance(obj_or_type, type) else type(obj_or_type)
    return [name for name, value in vars(cls).items()
            if isinstance(value, property) and not name.startswith("_")]


def _plain(value: Any) -> Any:
    if type(value) in OPTION_TYPES:
        return {name: _plain(getattr(value, name)) for name in field_names(value)}
    if hasattr(value, "tolist"):  # numpy arrays
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "__members__") and hasattr(value, "name"):  # enums
        return value.name
    return value


def _to_dict(self: Any) -> Dict[str, Any]:
    """Every field by name, nested structs as dicts, enums by name, arrays as lists."""
    return {name: _plain(getattr(self, name)) for name in field_names(self)}


def _resolve(obj: Any, path: str):
    parts = path.split(".")
    for part in parts[:-1]:
        if part not in field_names(obj):
            raise AttributeError(f"{type(obj).__name__} has no option {part!r} (in {path!r})")
        obj = getattr(obj, part)
    if parts[-1] not in field_names(obj):
        raise AttributeError(f"{type(obj).__name__} has no option {parts[-1]!r} (in {path!r})")
    return obj, parts[-1]


def _get(self: Any, path: str) -> Any:
    """The field at a dotted path, e.g. opts.get('input.depth.far_mm')."""
    obj, name = _resolve(self, path)
    return getattr(obj, name)


def _set(self: Any, path: str, value: Any) -> None:
    """Sets the field at a dotted path, e.g. opts.set('weights.semantic', 1e-7)."""
    obj, name = _resolve(self, path)
    current = getattr(obj, name)
    if hasattr(current, "__members__") and isinstance(value, str):  # an enum by name
        value = type(current).__members__[value.upper()]
    setattr(obj, name, value)


#: The element type of the fields that hold a list of structs.
_LIST_FIELDS = {(ObjectSegmentationOptions, "colors"): HsvRange}


def _update(self: Any, values: Dict[str, Any]) -> Any:
    """Sets fields from a dict as to_dict() returns it (nested dicts for nested structs, enums
    by name); returns self."""
    for name, value in values.items():
        current = getattr(self, name) if name in field_names(self) else None
        element = _LIST_FIELDS.get((type(self), name))
        if isinstance(value, dict) and type(current) in OPTION_TYPES:
            _update(current, value)
        elif element is not None and isinstance(value, (list, tuple)):
            _set(self, name, [element().update(v) if isinstance(v, dict) else v for v in value])
        else:
            _set(self, name, value)
    return self


def _repr(self: Any) -> str:
    fields = ", ".join(f"{k}={v!r}" for k, v in _to_dict(self).items())
    return f"{type(self).__name__}({fields})"


def _eq(self: Any, other: Any) -> bool:
    return type(self) is type(other) and _to_dict(self) == _to_dict(other)


for _cls in OPTION_TYPES:
    _cls.to_dict = _to_dict
    _cls.get = _get
    _cls.set = _set
    _cls.update = _update
    if _cls is not _hotrack.ObjectShapeSpec and _cls is not _hotrack.CameraIntrinsics:
        _cls.__repr__ = _repr
    if "__eq__" not in vars(_cls):
        _cls.__eq__ = _eq
        _cls.__hash__ = None  # type: ignore[assignment]
del _cls


# ---- conveniences over the native API ----

def track_sequence(sequence_dir: str, *, options: Optional[TrackerOptions] = None,
                   frames: Optional[int] = None, tracked_csv: Optional[str] = None,
                   labels: str = "forest") -> List[TrackResult]:
    """Tracks a sequence directory from its first frame, as ``hotrack track`` does (the same
    options: TrackerOptions.for_sequence and the object fitted from sequence.yaml), and returns
    one TrackResult per frame. ``tracked_csv``: also write the CLI's tracked.csv there.
    ``labels``: 'forest' (the shipped forests, default), 'oracle' (the sequence's labels/, an
    ablation) or 'none'. ``frames``: only the first N frames."""
    source = ImageSequenceSource.open(sequence_dir)
    info = source.info
    opts = options.copy() if options is not None else TrackerOptions.for_sequence(info)
    if labels == "forest":
        opts.part_classifier = PartClassifierChoice.FOREST
    elif labels in ("oracle", "none"):
        opts.part_classifier = PartClassifierChoice.NONE
    else:
        raise ValueError(f"labels={labels!r}: must be 'forest', 'oracle' or 'none'")
    tracker = Tracker.create(opts)
    if info.object.shape != _hotrack.ObjectShape.NONE:
        tracker.set_object_model(ObjectModel.from_shape(info.object))
    if labels == "oracle":
        tracker.set_part_classifier(OracleLabelClassifier.from_sequence(sequence_dir))
    writer = TrackedTableWriter.open(tracked_csv) if tracked_csv else None
    results: List[TrackResult] = []
    try:
        total = source.frame_count if frames is None else min(frames, source.frame_count)
        for i in range(total):
            frame = source.next()
            if frame is None:
                break
            result = tracker.track_frame(frame)
            if writer is not None:
                writer.write_result(result, frame.index if frame.index >= 0 else i)
            results.append(result)
    finally:
        if writer is not None:
            writer.close()
    return results


def evaluate_tracked(sequence_dir: str, tracked_csv: str,
                     thresholds_mm: Optional[Iterable[float]] = None):
    """Scores a tracked.csv against the sequence's groundtruth.csv with the library's error
    measure (the object's shape from sequence.yaml), as ``hotrack eval`` does; returns a
    SequenceEvaluation."""
    info = read_sequence_info(sequence_dir)
    truth = read_point_table(_os.path.join(sequence_dir, "groundtruth.csv"))
    estimate = read_point_table(tracked_csv)
    return evaluate_sequence(estimate, truth, info.object,
                             None if thresholds_mm is None else list(thresholds_mm))

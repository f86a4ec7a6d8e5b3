#!/usr/bin/env python3
"""Writes python/hotrack/__init__.pyi from the built module's pybind11 signatures and
docstrings (which are the C++ headers' comments), with nicer types where the binding takes a
plain `object` (numpy arrays, array-likes).

    PYTHONPATH=<build>/python /usr/bin/python3 python/tools/make_stubs.py [OUT.pyi]

Run it after changing the bindings; python/tests/test_stubs.py checks that the stub names
everything the module has."""

import inspect
import os
import re
import sys
import textwrap

import hotrack
from hotrack import _hotrack

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_OUT = os.path.join(HERE, "..", "hotrack", "__init__.pyi")

# Parameter types for arguments the binding takes as `object` (checked by hand in C++).
PARAM_TYPES = {
    "depth": "ArrayLike",
    "color": "Optional[ArrayLike]",
    "labels": "Optional[ArrayLike]",
    "rendered_depth_mm": "Optional[ArrayLike]",
    "points": "ArrayLike",
    "delta": "ArrayLike",
    "delta6": "ArrayLike",
    "v": "ArrayLike",
    "p": "ArrayLike",
    "q": "ArrayLike",
    "t": "ArrayLike",
    "axis_angle": "ArrayLike",
    "rotation": "ArrayLike",
    "translation": "ArrayLike",
    "matrix": "ArrayLike",
    "size_mm": "Optional[ArrayLike]",
    "thresholds_mm": "Optional[Sequence[float]]",
    "progress": "Optional[Callable[[str, int, int], Optional[bool]]]",
    "layout": "Optional[TrackedTableLayout]",
    "hand_scale": "Optional[float]",
    "frame": "Optional[int]",
}

# Parameters whose pybind11 type misses that None is accepted.
PARAM_OVERRIDES = {
    ("Tracker", "set_part_classifier", "classifier"): "Optional[PartClassifier]",
    ("RenderScene", "hand_model", "value"): "Optional[HandModel]",
}

# Return types for functions and properties bound as returning `object`.
RETURN_TYPES = {
    ("RgbdFrame", "color"): "Optional[_Array]",
    ("ImageSequenceSource", "next"): "Optional[RgbdFrame]",
    ("ImageSequenceSource", "read"): "Optional[RgbdFrame]",
    ("ImageSequenceSource", "__next__"): "RgbdFrame",
    ("ImageSequenceSource", "__iter__"): "Iterator[RgbdFrame]",
    ("TrackResult", "object_pose"): "Optional[_Array]",
    ("PointTable", "find"): "Optional[AnnotatedPoints]",
    ("RenderScene", "hand_model"): "Optional[HandModel]",
    ("RenderScene", "hand_mesh"): "Optional[MeshHand]",
    ("FrameError", "fingertips_mm"): "Optional[float]",
    ("FrameError", "corners_mm"): "Optional[float]",
    ("FrameError", "combined_mm"): "Optional[float]",
    ("ErrorStats", "mean_mm"): "Optional[float]",
    ("ErrorStats", "stddev_mm"): "Optional[float]",
    ("SequenceWriter", "__enter__"): "SequenceWriter",
    ("TrackedTableWriter", "__enter__"): "TrackedTableWriter",
    ("Renderer", "render"): "Tuple[RgbdFrame, _Array]",
    ("TrackResult", "proposals"): "Tuple[ProposalEnergies, ProposalEnergies]",
    ("SequenceEvaluation", "curve_arrays"): "Tuple[_Array, _Array]",
}

PY_HELPERS = '''
# ---- pure-Python helpers (hotrack/__init__.py) ----

OPTION_TYPES: Tuple[type, ...]

def field_names(obj_or_type: Any) -> List[str]:
    """The names of a bound struct's fields (its properties), in definition order."""
    ...

def track_sequence(sequence_dir: str, *, options: Optional[TrackerOptions] = ...,
                   frames: Optional[int] = ..., tracked_csv: Optional[str] = ...,
                   labels: str = ...) -> List[TrackResult]:
    """Tracks a sequence directory as `hotrack track` does; one TrackResult per frame;
    tracked_csv: also write the CLI's tracked.csv; labels 'forest', 'oracle' or 'none'."""
    ...

def evaluate_tracked(sequence_dir: str, tracked_csv: str,
                     thresholds_mm: Optional[Iterable[float]] = ...) -> SequenceEvaluation:
    """Scores a tracked.csv against the sequence's groundtruth.csv (as `hotrack eval`)."""
    ...
'''

# Methods __init__.py adds to every option struct.
OPTION_METHODS = '''
    def to_dict(self) -> Dict[str, Any]:
        """Every field by name, nested structs as dicts, enums by name, arrays as lists."""
        ...
    def get(self, path: str) -> Any:
        """The field at a dotted path, e.g. opts.get('input.depth.far_mm')."""
        ...
    def set(self, path: str, value: Any) -> None:
        """Sets the field at a dotted path, e.g. opts.set('weights.semantic', 1e-7)."""
        ...
    def update(self, values: Dict[str, Any]) -> Any:
        """Sets fields from a dict as to_dict() returns it; returns self."""
        ...'''


def clean_type(t, owner=None, name=None):
    t = t.strip()
    t = t.replace("hotrack._hotrack.", "")
    # numpy.ndarray[numpy.float64[3, 1]] and the like: _Array
    while "numpy.ndarray[" in t:
        start = t.index("numpy.ndarray[")
        i = start + len("numpy.ndarray[")
        depth = 1
        while depth:
            depth += {"[": 1, "]": -1}.get(t[i], 0)
            i += 1
        t = t[:start] + "_Array" + t[i:]
    t = t.replace("numpy.ndarray", "_Array")
    t = re.sub(r"(\w)\[(\d+)\]", r"\1", t)  # List[float[3]] -> List[float]
    t = t.replace("json", "Any")
    return t


def split_params(s):
    out, depth, cur = [], 0, ""
    for ch in s:
        if ch in "[(<":
            depth += 1
        elif ch in "])>":
            depth -= 1
        if ch == "," and depth == 0:
            out.append(cur)
            cur = ""
        else:
            cur += ch
    if cur.strip():
        out.append(cur)
    return [p.strip() for p in out]


SIG = re.compile(r"^(\w+)?\((.*)\)\s*->\s*(.+)$")


def convert_signature(line, owner, fname, static):
    m = SIG.match(line.strip())
    if not m:
        return None
    params, ret = m.group(2), m.group(3)
    out = []
    for i, p in enumerate(split_params(params)):
        if p in ("*", "*args", "**kwargs"):
            out.append(p)
            continue
        name, _, rest = p.partition(":")
        name = name.strip()
        typ, _, default = rest.partition("=")
        typ = clean_type(typ)
        if typ == "handle":
            typ = "object"
        if fname == "__eq__" and i == 1:
            typ = "object"
        if i == 0 and owner and not static and name in ("self", "arg0"):
            out.append("self")
            continue
        if (owner, fname, name) in PARAM_OVERRIDES:
            typ = PARAM_OVERRIDES[(owner, fname, name)]
        elif typ == "object" and name in PARAM_TYPES:
            typ = PARAM_TYPES[name]
        elif typ == "object":
            typ = "Any"
        out.append(f"{name}: {typ}" + (" = ..." if default.strip() else ""))
    ret = clean_type(ret)
    if ret == "object":
        ret = RETURN_TYPES.get((owner, fname), "Any")
    elif (owner, fname) in RETURN_TYPES:
        ret = RETURN_TYPES[(owner, fname)]
    return f"({', '.join(out)}) -> {ret}"


def doc_lines(doc, indent):
    doc = (doc or "").strip()
    if not doc:
        return []
    wrapped = textwrap.fill(doc.replace('"""', "'''"), 96 - len(indent),
                            break_long_words=False, break_on_hyphens=False)
    lines = wrapped.split("\n")
    if len(lines) == 1:
        return [f'{indent}"""{lines[0]}"""']
    return [f'{indent}"""{lines[0]}'] + [indent + l for l in lines[1:]] + [f'{indent}"""']


def parse_overloads(doc, name):
    """[(signature line, doc)] from a pybind11 docstring."""
    doc = doc or ""
    lines = doc.split("\n")
    if len(lines) > 1 and lines[1].strip() == "Overloaded function.":
        parts = re.split(r"\n\d+\. ", "\n" + doc.split("Overloaded function.", 1)[1].strip())
        out = []
        for part in parts:
            part = part.strip()
            if not part:
                continue
            sig, _, rest = part.partition("\n")
            out.append((sig, rest.strip()))
        return out
    sig, _, rest = doc.partition("\n")
    return [(sig, rest.strip())]


def function_stub(fn, name, owner, indent, static=False):
    out = []
    overloads = parse_overloads(fn.__doc__, name)
    for sig, doc in overloads:
        conv = convert_signature(sig if sig.startswith(name) or sig.startswith("(") else name + sig,
                                 owner, name, static)
        if conv is None:
            if name == "__init__":
                return []  # no constructor: the class is made by its static factory
            conv = "(self, *args: Any, **kwargs: Any) -> Any" if owner and not static else \
                "(*args: Any, **kwargs: Any) -> Any"
        if len(overloads) > 1:
            out.append(f"{indent}@overload")
        if static:
            out.append(f"{indent}@staticmethod")
        out.append(f"{indent}def {name}{conv}:")
        body = doc_lines(doc, indent + "    ")
        out.extend(body if body else [])
        out.append(f"{indent}    ...")
    return out


def property_stub(prop, name, owner, indent):
    sig = (prop.fget.__doc__ or "").split("\n")[0] if prop.fget else ""
    m = SIG.match(sig.strip())
    typ = clean_type(m.group(3)) if m else "Any"
    if typ == "object" or (owner, name) in RETURN_TYPES:
        typ = RETURN_TYPES.get((owner, name), "Any")
    out = [f"{indent}@property", f"{indent}def {name}(self) -> {typ}:"]
    out.extend(doc_lines(prop.__doc__ if prop.__doc__ and not prop.__doc__.startswith("(") else "",
                         indent + "    "))
    out.append(f"{indent}    ...")
    if prop.fset is not None:
        setter_type = typ
        if typ.startswith("_Array"):
            setter_type = "ArrayLike"
        elif typ.startswith("Optional[_Array"):
            setter_type = "Optional[ArrayLike]"
        out += [f"{indent}@{name}.setter", f"{indent}def {name}(self, value: {setter_type}) -> None: ..."]
    return out


def is_enum(cls):
    return hasattr(cls, "__members__") and "__entries" in vars(cls)


def class_stub(cls):
    name = cls.__name__
    lines = []
    if is_enum(cls):
        lines.append(f"class {name}:")
        lines.extend(doc_lines(cls.__doc__, "    "))
        for member in cls.__members__:
            lines.append(f"    {member}: ClassVar[{name}]")
        lines += [
            "    __members__: ClassVar[Dict[str, Any]]",
            "    def __init__(self, value: int) -> None: ...",
            "    def __int__(self) -> int: ...",
            "    def __index__(self) -> int: ...",
            "    def __eq__(self, other: object) -> bool: ...",
            "    def __hash__(self) -> int: ...",
            "    @property",
            "    def name(self) -> str: ...",
            "    @property",
            "    def value(self) -> int: ...",
            "",
        ]
        return lines
    bases = [b.__name__ for b in cls.__bases__ if b.__module__.startswith("hotrack")]
    lines.append(f"class {name}({', '.join(bases)}):" if bases else f"class {name}:")
    lines.extend(doc_lines(cls.__doc__, "    "))
    for attr, value in vars(cls).items():
        if attr.startswith("_") and attr not in ("__init__", "__eq__", "__len__", "__iter__",
                                                 "__next__", "__enter__", "__exit__", "__mul__",
                                                 "__copy__", "__deepcopy__"):
            continue
        if attr in ("to_dict", "get", "set", "update") and cls in hotrack.OPTION_TYPES:
            continue
        if isinstance(value, property):
            lines.extend(property_stub(value, attr, name, "    "))
        elif isinstance(value, staticmethod) or type(value).__name__ == "staticmethod":
            lines.extend(function_stub(value.__func__, attr, name, "    ", static=True))
        elif callable(value) and getattr(value, "__doc__", None):
            if attr == "__init__" and "Overloaded" not in (value.__doc__ or "") and \
                    value.__doc__.startswith("__init__(*args"):
                continue
            lines.extend(function_stub(value, attr, name, "    "))
    if cls in hotrack.OPTION_TYPES:
        lines.extend(OPTION_METHODS.strip("\n").split("\n"))
    lines.append("")
    return lines


def exception_stub(cls):
    bases = []
    for b in cls.__bases__:
        bases.append(b.__name__)
    lines = [f"class {cls.__name__}({', '.join(bases)}):"]
    lines.extend(doc_lines(cls.__doc__, "    "))
    lines += ["    code: str", ""]
    return lines


def main():
    out_path = sys.argv[1] if len(sys.argv) > 1 else DEFAULT_OUT
    lines = [
        '"""Type stubs of the hotrack package (generated by python/tools/make_stubs.py from the',
        'module\'s signatures and docstrings; docstrings are the C++ headers\' comments)."""',
        "",
        "from typing import Any, Callable, ClassVar, Dict, Iterable, Iterator, List, Optional, "
        "Sequence, Tuple, overload",
        "",
        "import numpy",
        "from numpy.typing import ArrayLike, NDArray as _NDArray",
        "",
        "_Array = _NDArray[Any]",
        "",
        "__version__: str",
        "",
    ]
    names = [n for n in dir(_hotrack) if not n.startswith("_")]
    # module attributes first
    for n in names:
        v = getattr(_hotrack, n)
        if isinstance(v, (int, float, str)) and not inspect.isclass(v):
            lines.append(f"{n}: {type(v).__name__}")
        elif isinstance(v, list):
            lines.append(f"{n}: List[{type(v[0]).__name__ if v else 'Any'}]")
    lines.append("")
    exceptions = [getattr(_hotrack, n) for n in names
                  if inspect.isclass(getattr(_hotrack, n)) and issubclass(getattr(_hotrack, n), BaseException)]
    exceptions.sort(key=lambda c: (c.__name__ != "Error", c.__name__))
    for cls in exceptions:
        lines.extend(exception_stub(cls))
    classes = [getattr(_hotrack, n) for n in names
               if inspect.isclass(getattr(_hotrack, n)) and not issubclass(getattr(_hotrack, n), BaseException)]
    # bases before derived classes
    classes.sort(key=lambda c: (len(c.__mro__), c.__name__))
    for cls in classes:
        lines.extend(class_stub(cls))
    for n in names:
        v = getattr(_hotrack, n)
        if callable(v) and not inspect.isclass(v):
            lines.extend(function_stub(v, n, None, ""))
            lines.append("")
    lines.append(PY_HELPERS.strip("\n"))
    text = "\n".join(lines).rstrip() + "\n"
    with open(out_path, "w") as f:
        f.write(text)
    print(f"wrote {out_path}: {len(text.splitlines())} lines")


if __name__ == "__main__":
    main()

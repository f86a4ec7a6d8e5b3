"""Every field of the option structs and of TrackResult in the C++ headers is bound by name: a
field added to a header without a binding fails here, naming it (python/src/options.cc,
synth.cc, sequence.cc or tracker.cc is where it goes)."""

import os
import re

import pytest

import hotrack

INCLUDE = os.path.join(os.path.dirname(__file__), "..", "..", "include", "hotrack")

# Struct name -> the fields not bound on purpose.
STRUCTS = {
    "TrackerOptions": set(), "InitOptions": set(), "InputOptions": set(),
    "DepthRangeOptions": set(), "SupportPlaneOptions": set(), "ObjectSegmentationOptions": set(),
    "HandRegionOptions": set(), "QuadtreeOptions": set(), "VisibilityOptions": set(),
    "EnergyWeights": set(), "EnergyOptions": set(), "TouchOptions": set(),
    "OptimizerOptions": set(), "ForestClassifierOptions": set(), "OracleLabelOptions": set(),
    "ObjectFitOptions": set(), "HsvRange": set(), "HsvPickOptions": set(), "SequenceInfo": set(),
    "SensorNoiseOptions": set(), "CameraIntrinsics": set(), "ObjectShapeSpec": set(),
    "TrackResult": set(), "TrainingSetOptions": {"progress"},
    "BenchmarkOptions": {"progress"},  # a write_benchmark* argument instead
}

FIELD = re.compile(r"^\s*(?:[\w:<>,\s]+?)\s+(\w+)\s*(?:=[^;]*|\{[^;]*\})?;")


def header_fields():
    text = ""
    for name in sorted(os.listdir(INCLUDE)):
        if name.endswith(".h"):
            with open(os.path.join(INCLUDE, name)) as f:
                text += f.read() + "\n"
    out = {}
    for struct in STRUCTS:
        m = re.search(r"struct (?:HOTRACK_EXPORT )?" + struct + r" \{\n", text)
        assert m, struct
        depth, i, body = 1, m.end(), []
        line = ""
        while depth:
            ch = text[i]
            depth += {"{": 1, "}": -1}.get(ch, 0)
            if ch == "\n":
                body.append(line)
                line = ""
            elif depth == 1 or ch in "{}":
                line += ch
            i += 1
        fields = []
        for line in body:
            code = line.split("//")[0]
            if "(" in code or code.strip().startswith(("static", "using", "friend", "}")):
                continue
            fm = FIELD.match(code)
            if fm:
                fields.append(fm.group(1))
        out[struct] = fields
    return out


@pytest.mark.skipif(not os.path.isdir(INCLUDE), reason="not run from a source tree")
def test_every_header_field_is_bound():
    missing = []
    for struct, fields in header_fields().items():
        assert fields, struct
        bound = set(hotrack.field_names(getattr(hotrack, struct)))
        for f in fields:
            if f not in bound and f not in STRUCTS[struct]:
                missing.append(f"{struct}.{f}")
    assert not missing, f"fields of the headers without a binding: {missing}"

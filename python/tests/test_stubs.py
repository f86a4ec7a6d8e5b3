"""The type stubs (hotrack/__init__.pyi) parse and name everything the module has."""

import ast
import inspect
import os

import hotrack
from hotrack import _hotrack

STUB = os.path.join(os.path.dirname(hotrack.__file__), "__init__.pyi")


def _stub_tree():
    with open(STUB) as f:
        return ast.parse(f.read())


def _top_names(tree):
    names = {}
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names[node.target.id] = node
        elif isinstance(node, ast.Assign):
            for t in node.targets:
                if isinstance(t, ast.Name):
                    names[t.id] = node
    return names


def test_stub_covers_module():
    names = _top_names(_stub_tree())
    public = [n for n in dir(_hotrack) if not n.startswith("_")]
    missing = [n for n in public if n not in names]
    assert not missing, missing
    for n in ("track_sequence", "evaluate_tracked", "field_names", "OPTION_TYPES"):
        assert n in names, n


def test_stub_classes_cover_members():
    names = _top_names(_stub_tree())
    missing = []
    for name in dir(_hotrack):
        obj = getattr(_hotrack, name)
        if name.startswith("_") or not inspect.isclass(obj) or issubclass(obj, BaseException):
            continue
        node = names[name]
        members = {n.name for n in node.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
        members |= {n.target.id for n in node.body
                    if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)}
        for attr, value in vars(obj).items():
            if attr.startswith("_") or attr in members:
                continue
            if hasattr(obj, "__members__") and attr in obj.__members__:
                continue  # enum values are listed as annotated names below
            missing.append(f"{name}.{attr}")
    assert not missing, missing

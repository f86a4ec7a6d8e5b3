"""Inputs at the edges never crash the interpreter: each case runs in a child process and must
end in a Python exception or a result, never in a signal."""

import subprocess
import sys
import textwrap

CASES = r'''
import math, pickle
import numpy as np
import hotrack as h

cam = h.default_synth_camera()
nan, inf = float("nan"), float("inf")

def enum_values():
    for E in (h.HandFinger, h.HandBone, h.HandKeypoint, h.PartLabel, h.TrackStatus,
              h.BenchmarkSequence, h.HandViewpoint, h.ProposalMode, h.ObjectShape):
        for v in (-1, 99, 2**40):
            try:
                E(v)
            except ValueError:
                continue
            raise AssertionError(f"{E.__name__}({v}) accepted")

def hand_model_indices():
    m = h.HandModel()
    for f in h.HandFinger.__members__.values():
        m.fingertip_gaussian(f)
    for b in h.HandBone.__members__.values():
        m.bone_length(b)

def empty_frames(tmp):
    t = h.Tracker.create(opts())
    for call in (lambda: t.track_frame(h.RgbdFrame()),
                 lambda: h.apply_sensor_noise(h.SensorNoiseOptions(), 1, h.RgbdFrame())):
        try:
            call()
        except ValueError:
            pass

def opts():
    o = h.TrackerOptions()
    o.camera = cam
    o.part_classifier = h.PartClassifierChoice.NONE
    o.two_threads = False
    return o

def nan_poses():
    t = h.Tracker.create(opts())
    p = h.ScenePose()
    p.hand.translation = [nan, 0, 400]
    expect(ValueError, t.set_pose, p)
    hp = h.HandPose()
    hp.rotation = np.full((3, 3), nan)
    expect(ValueError, h.HandModel().evaluate, hp)
    expect(ValueError, h.object_apply_increment, h.RigidPose(), [inf] * 6)
    expect(ValueError, h.ObjectModel.from_points, np.full((10, 3), nan))

def expect(exc, fn, *args):
    try:
        fn(*args)
    except exc:
        return
    raise AssertionError(f"{fn} did not raise {exc}")

def renderer_edges():
    r = h.Renderer.create(cam)
    r.render(h.RenderScene())
    s = h.RenderScene()
    s.hand_mesh = None
    s.hand_model = None
    r.render(s)
    bad = h.CameraIntrinsics(0, 0, 0, 0, 0, 0)
    expect(ValueError, h.Renderer.create, bad)
    script = h.BenchmarkScript.create(h.BenchmarkSequence.RIGID)
    for t in (nan, inf, -1.0):
        expect(ValueError, script.state_at, t)
        expect(ValueError, script.scene_at, t)
    expect(ValueError, h.benchmark_ground_truth_row, script.hand_model, script.state_at(0),
           script.object, cam, np.zeros((10, 10), np.uint16), 0)

def sequence_edges(tmp):
    info = h.SequenceInfo()
    info.camera = cam
    w = h.SequenceWriter.create(tmp + "/s", info)
    expect(ValueError, w.write_frame, h.RgbdFrame())
    w.write(np.zeros((240, 320), np.uint16))
    w.finish()
    src = h.ImageSequenceSource.open(tmp + "/s")
    for i in (10**12, 1, -1):
        try:
            src.read(i)
        except (ValueError, OSError, RuntimeError):
            pass
    for i in (-1, 10**12):
        try:
            src.read_labels(i)
        except (ValueError, OSError, RuntimeError):
            pass
        try:
            src.seek(i)
        except (ValueError, OSError, RuntimeError):
            pass

def table_edges(tmp):
    table = h.PointTable()
    row = h.AnnotatedPoints()
    row.extra = [1.0, None, 2.0]
    table.rows = [row, row]
    try:
        h.write_point_table(tmp + "/t.csv", table)
    except (ValueError, OSError, RuntimeError):
        pass
    truth = h.AnnotatedPoints()
    tips = np.full((5, 3), nan)
    tips[0] = [inf, 0, 0]
    truth.fingertips = tips
    expect(ValueError, h.evaluate_frame, h.AnnotatedPoints(), truth, h.ObjectShapeSpec())
    with h.TrackedTableWriter.open(tmp + "/tr.csv") as tw:
        r = h.TrackedRow()
        r.frame = 3
        tw.write(r)
        expect(ValueError, tw.write, r)

def pickles():
    for bad in [(np.zeros(3),), ("x",), ()]:
        for cls in (h.HandPose, h.RigidPose):
            obj = cls.__new__(cls)
            try:
                obj.__setstate__(bad)
            except (ValueError, TypeError, IndexError, RuntimeError):
                pass
    p = h.RigidPose.from_axis_angle([0, 1, 0], [1, 2, 3])
    assert pickle.loads(pickle.dumps(p)).matrix().tolist() == p.matrix().tolist()

def generator_edges():
    o = h.TrainingSetOptions()
    o.count = 1
    g = h.TrainingImageGenerator.create(o)
    expect(ValueError, g.generate, -1)
    b = h.BenchmarkOptions()
    b.frames = 10**9
    expect(ValueError, h.write_benchmark_sequence, h.BenchmarkSequence.RIGID, "/nonexistent/x", b)

def loaders(tmp):
    for fn in (h.MeshHand.load, h.HandModel.load, h.ObjectModel.load, h.read_point_table,
               h.read_sequence_info, h.ImageSequenceSource.open):
        expect(OSError, fn, tmp + "/none")
    f = h.ForestClassifierOptions()
    f.model_dir = tmp
    expect(OSError, h.ForestClassifier.load, f)

import tempfile
with tempfile.TemporaryDirectory() as tmp:
    for case in (enum_values, hand_model_indices, lambda: empty_frames(tmp), nan_poses,
                 renderer_edges, lambda: sequence_edges(tmp), lambda: table_edges(tmp),
                 pickles, generator_edges, lambda: loaders(tmp)):
        print("case", getattr(case, "__name__", "?"), flush=True)
        case()
print("DONE", flush=True)
'''


def test_edge_inputs_never_crash():
    p = subprocess.run([sys.executable, "-c", textwrap.dedent(CASES)], capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0 and "DONE" in p.stdout, (p.returncode, p.stdout[-2000:],
                                                      p.stderr[-3000:])

"""The renderer, sensor noise, scripts and training images."""

import numpy as np
import pytest

import hotrack


def test_render_scene_of_script():
    script = hotrack.BenchmarkScript.create(hotrack.BenchmarkSequence.RIGID)
    assert script.natural_frame_count == 400
    scene = script.scene_at(0.5)
    assert scene.hand_model is not None
    del script  # the scene keeps its own hand model
    renderer = hotrack.Renderer.create(hotrack.default_synth_camera())
    frame, labels = renderer.render(scene)
    assert frame.depth.shape == (240, 320) and frame.color.shape == (240, 320, 3)
    assert labels.shape == (240, 320)
    assert (labels == int(hotrack.PartLabel.OBJECT)).any()
    assert (labels == int(hotrack.PartLabel.PALM)).any()
    before = frame.depth.copy()
    noisy = hotrack.RgbdFrame(frame.depth, frame.color)
    hotrack.apply_sensor_noise(hotrack.SensorNoiseOptions(), 7, frame)
    hotrack.apply_sensor_noise(hotrack.SensorNoiseOptions(), 7, noisy)
    np.testing.assert_array_equal(frame.depth, noisy.depth)  # deterministic under a seed
    assert not np.array_equal(before, frame.depth)


def test_scene_fields_and_validation():
    scene = hotrack.RenderScene()
    scene.hand_model = hotrack.HandModel()
    pose = hotrack.HandPose()
    pose.translation = [0, 0, 450]
    scene.hand_pose = pose
    scene.object = hotrack.ObjectShapeSpec(hotrack.ObjectShape.SPHERE, [60])
    scene.cam_from_object = hotrack.RigidPose.from_axis_angle([0, 0, 0], [0, 80, 420])
    plane = hotrack.RenderPlane()
    plane.offset_mm = -1100
    scene.planes = [plane]
    scene.validate()
    frame, labels = hotrack.Renderer.create(hotrack.default_synth_camera()).render(scene)
    assert frame.depth.max() == 1100
    scene.forearm_length_mm = 700
    with pytest.raises(ValueError, match="forearm_length_mm"):
        scene.validate()


def test_script_state_and_truth_row():
    script = hotrack.BenchmarkScript.create(hotrack.BenchmarkSequence.PINCH)
    state = script.state_at(0.0)
    row = hotrack.benchmark_ground_truth_row(script.hand_model, state, script.object,
                                             hotrack.default_synth_camera(), None, 0)
    assert not np.isnan(row.fingertips).any()
    assert len(row.extra) == 33
    with pytest.raises(ValueError):
        script.state_at(-1.0)


def test_training_image_generator():
    options = hotrack.TrainingSetOptions()
    options.count = 2
    gen = hotrack.TrainingImageGenerator.create(options)
    image = gen.generate(1)
    assert image.labels.shape == (240, 320)
    assert image.frame.depth.shape == (240, 320)
    assert image.viewpoint in hotrack.HandViewpoint.__members__.values()
    again = gen.generate(1)
    np.testing.assert_array_equal(image.frame.depth, again.frame.depth)
    options.count = 0
    with pytest.raises(ValueError, match="count"):
        hotrack.TrainingImageGenerator.create(options)

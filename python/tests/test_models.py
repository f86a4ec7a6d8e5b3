"""Hand and object models, poses, kinematics; load/save round trips."""

import numpy as np
import pytest

import hotrack


def test_hand_model_defaults_and_kinematics():
    h = hotrack.HandModel()
    assert h.side == hotrack.HandSide.RIGHT and h.scale == 1.0
    pose = hotrack.HandPose()
    pose.translation = [0, 0, 500]
    k = h.evaluate(pose, with_jacobians=True)
    assert k["keypoints"].shape == (21, 3)
    assert k["gaussian_means"].shape == (30, 3)
    assert k["jacobians"].shape == (51, 3, 26)
    np.testing.assert_allclose(k["keypoints"][0], [0, 0, 500])
    # translation columns of the wrist's Jacobian are the identity
    np.testing.assert_allclose(k["jacobians"][0][:, :3], np.eye(3), atol=1e-12)
    left = hotrack.HandModel.default_model(hotrack.HandSide.LEFT, 1.1)
    assert left.side == hotrack.HandSide.LEFT and left.scale == pytest.approx(1.1)
    with pytest.raises(ValueError, match="scale"):
        hotrack.HandModel.default_model(hotrack.HandSide.LEFT, 5.0)
    assert len(hotrack.hand_dof_names()) == 26
    assert hotrack.hand_dof_names()[6] == "thumb_cmc_flexion"


@pytest.mark.parametrize("ext", ["yaml", "json"])
def test_hand_model_save_load(tmp_path, ext):
    spec = hotrack.HandModelSpec.defaults(hotrack.HandSide.LEFT, 0.9)
    bones = spec.bones
    bones[4].length_mm *= 1.05
    spec.bones = bones
    model = hotrack.HandModel.create(spec)
    path = str(tmp_path / f"hand.{ext}")
    model.save(path)
    loaded = hotrack.HandModel.load(path)
    assert loaded.spec == model.spec
    bad = model.spec
    bad.scale = 10
    with pytest.raises(ValueError, match="scale"):
        hotrack.HandModel.create(bad)


def test_hand_pose_vector_roundtrip():
    v = np.zeros(26)
    v[:3] = [10, -20, 400]
    v[3:6] = [0.1, 0.2, -0.3]
    v[6:] = np.linspace(-0.2, 0.5, 20)
    p = hotrack.HandPose.from_vector(v)
    np.testing.assert_allclose(p.to_vector(), v, atol=1e-12)
    p.angles[3] = 0.7  # a writable view
    assert p.to_vector()[9] == pytest.approx(0.7)
    d = np.zeros(26)
    d[0] = 5
    p.apply_increment(d)
    assert p.translation[0] == pytest.approx(15)


def test_rigid_pose():
    p = hotrack.RigidPose.from_axis_angle([0, 0, np.pi / 2], [1, 2, 3])
    np.testing.assert_allclose(p.transform([1, 0, 0]), [1, 3, 3], atol=1e-12)
    q = p * p.inverse()
    np.testing.assert_allclose(q.matrix(), np.eye(4), atol=1e-12)
    m = p.matrix()
    np.testing.assert_allclose(hotrack.RigidPose.from_matrix(m).matrix(), m)
    np.testing.assert_allclose(p.axis_angle(), [0, 0, np.pi / 2], atol=1e-12)
    w = hotrack.RigidPose.from_quaternion(p.quaternion(), [1, 2, 3])
    assert hotrack.rotation_distance(w, p) < 1e-9
    pts = np.array([[1, 0, 0], [0, 1, 0]], float)
    assert p.transform(pts).shape == (2, 3)


@pytest.mark.parametrize("ext", ["yaml", "json"])
def test_object_model_save_load(tmp_path, ext):
    spec = hotrack.ObjectShapeSpec(hotrack.ObjectShape.BOX, [40, 60, 90])
    fit = hotrack.ObjectFitOptions()
    fit.n_gaussians = 12
    obj = hotrack.ObjectModel.from_shape(spec, fit)
    assert obj.gaussian_count == 12 and not obj.empty
    g = obj.local_gaussians()
    assert g["means"].shape == (12, 3) and g["sigmas"].shape == (12,)
    assert obj.local_corners.shape == (3, 3)
    path = str(tmp_path / f"obj.{ext}")
    obj.save(path)
    assert hotrack.ObjectModel.load(path) == obj
    corners = obj.corners_in_camera(hotrack.RigidPose.from_axis_angle([0, 0, 0], [0, 0, 500]))
    np.testing.assert_allclose(corners[0], [-20, -30, 455])
    cyl = hotrack.object_corners_local(hotrack.ObjectShapeSpec(hotrack.ObjectShape.CYLINDER,
                                                                [50, 100]))
    assert np.isnan(cyl[1]).all() and not np.isnan(cyl[0]).any()


def test_object_model_from_points():
    rng = np.random.default_rng(1)
    pts = rng.uniform(-20, 20, size=(2000, 3))
    obj = hotrack.ObjectModel.from_points(pts, hotrack.ObjectPointKind.INTERIOR)
    assert obj.gaussian_count == 32
    with pytest.raises(ValueError, match="points"):
        hotrack.ObjectModel.from_points(np.zeros((3, 2)))
    with pytest.raises(ValueError):
        hotrack.ObjectModel.from_points(np.zeros((2, 3)))

"""Every bad array raises InvalidArgumentError (a ValueError) naming what was expected, and
every good layout (C or Fortran order, crops, negative strides, unaligned, read-only, broadcast)
is accepted and tracks exactly like the C-contiguous original."""

import numpy as np
import pytest

import hotrack

H, W = 240, 320


def _depth(frames):
    return frames[3][0]


def _color(frames):
    return frames[3][1]


BAD_DEPTH = [
    ("float32", lambda d: d.astype(np.float32), "uint16"),
    ("float64", lambda d: d.astype(np.float64), "uint16"),
    ("int16", lambda d: d.astype(np.int16), "uint16"),
    ("int32", lambda d: d.astype(np.int32), "uint16"),
    ("uint8", lambda d: d.astype(np.uint8), "uint16"),
    ("bool", lambda d: d > 0, "uint16"),
    ("big-endian", lambda d: d.astype(">u2"), "native byte order"),
    ("1-D", lambda d: d.ravel(), "2-D"),
    ("3-D", lambda d: d[:, :, None], "2-D"),
    ("0-D", lambda d: np.uint16(5), "2-D"),
    ("wrong width", lambda d: np.zeros((H, W + 1), np.uint16), "does not match the camera"),
    ("wrong height", lambda d: np.zeros((H - 1, W), np.uint16), "does not match the camera"),
    ("transposed", lambda d: d.T, "does not match the camera"),
    ("half size", lambda d: d[::2, ::2], "does not match the camera"),
    ("empty rows", lambda d: np.zeros((0, W), np.uint16), "empty"),
    ("empty", lambda d: np.zeros((0, 0), np.uint16), "empty"),
    ("list", lambda d: d.tolist(), "uint16"),
    ("None", lambda d: None, "uint16"),
    ("string", lambda d: "depth.png", "uint16"),
    ("object", lambda d: object(), "uint16"),
]

BAD_COLOR = [
    ("float32", lambda c: c.astype(np.float32), "uint8"),
    ("uint16", lambda c: c.astype(np.uint16), "uint8"),
    ("2-D", lambda c: c[:, :, 0], "(height, width, 3)"),
    ("4 channels", lambda c: np.concatenate([c, c[:, :, :1]], axis=2), "(height, width, 3)"),
    ("1 channel", lambda c: c[:, :, :1], "(height, width, 3)"),
    ("channels first", lambda c: np.ascontiguousarray(np.moveaxis(c, 2, 0)), "(height, width, 3)"),
    ("wrong size", lambda c: c[:120, :160], "does not match the depth"),
    ("4-D", lambda c: c[None], "(height, width, 3)"),
    ("list", lambda c: c.tolist(), "uint8"),
]


@pytest.mark.parametrize("name,make,expected", BAD_DEPTH, ids=[b[0] for b in BAD_DEPTH])
def test_bad_depth_raises_value_error(cheap_tracker, frames, name, make, expected):
    with pytest.raises(hotrack.InvalidArgumentError) as e:
        cheap_tracker.track(make(_depth(frames)), _color(frames))
    assert isinstance(e.value, ValueError)
    assert "depth" in str(e.value) and expected in str(e.value), str(e.value)
    assert e.value.code == "invalid argument"


@pytest.mark.parametrize("name,make,expected", BAD_COLOR, ids=[b[0] for b in BAD_COLOR])
def test_bad_color_raises_value_error(cheap_tracker, frames, name, make, expected):
    with pytest.raises(ValueError) as e:
        cheap_tracker.track(_depth(frames), make(_color(frames)))
    assert "color" in str(e.value) and expected in str(e.value), str(e.value)


@pytest.mark.parametrize("scale", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_depth_scale_raises_value_error(cheap_tracker, frames, scale):
    with pytest.raises(ValueError, match="scale"):
        cheap_tracker.track(_depth(frames), _color(frames), depth_scale_mm=scale)


def test_wrong_type_for_keyword_is_type_error(cheap_tracker, frames):
    with pytest.raises(TypeError):
        cheap_tracker.track(_depth(frames), _color(frames), depth_scale_mm="one")


def test_tracker_usable_after_errors(cheap_tracker, frames):
    for _, make, _ in BAD_DEPTH:
        with pytest.raises(ValueError):
            cheap_tracker.track(make(_depth(frames)))
    cheap_tracker.reset()
    r = cheap_tracker.track(_depth(frames), _color(frames), index=3)
    assert r.frame_index == 3
    assert r.status in (hotrack.TrackStatus.INITIALIZED, hotrack.TrackStatus.NO_HAND)


def _first_frame_params(tracker, depth, color):
    tracker.reset()
    r = tracker.track(depth, color)
    return r.status, r.hand_params, r.fingertips


def _unaligned_copy(a):
    buf = np.zeros(a.nbytes + 1, np.uint8)
    view = buf[1:].view(a.dtype).reshape(a.shape)
    view[...] = a
    assert not view.flags.aligned or a.dtype.itemsize == 1
    return view


def _crop_of_larger(a, pad=7):
    big = np.zeros((a.shape[0] + 2 * pad, a.shape[1] + 2 * pad) + a.shape[2:], a.dtype)
    big[pad:-pad, pad:-pad] = a
    view = big[pad:-pad, pad:-pad]
    assert not view.flags.c_contiguous
    return view


def _negative_strides(a):
    view = np.ascontiguousarray(a[::-1])[::-1]
    assert view.strides[0] < 0
    return view


def _read_only(a):
    view = a.view()
    view.flags.writeable = False
    return view


def _column_strided(a):
    big = np.repeat(a, 2, axis=1)
    return big[:, ::2]


LAYOUTS = [
    ("fortran", np.asfortranarray),
    ("crop", _crop_of_larger),
    ("negative strides", _negative_strides),
    ("unaligned", _unaligned_copy),
    ("read-only", _read_only),
    ("column strided", _column_strided),
]


@pytest.mark.parametrize("name,layout", LAYOUTS, ids=[l[0] for l in LAYOUTS])
def test_layouts_track_like_c_order(cheap_tracker, frames, name, layout):
    depth, color = _depth(frames), _color(frames)
    ref = _first_frame_params(cheap_tracker, depth, color)
    d2 = layout(depth)
    c2 = color if name == "unaligned" else layout(color)
    np.testing.assert_array_equal(d2, depth)
    np.testing.assert_array_equal(c2, color)
    got = _first_frame_params(cheap_tracker, d2, c2)
    assert got[0] == ref[0]
    np.testing.assert_array_equal(got[1], ref[1])
    np.testing.assert_array_equal(got[2], ref[2])


def test_broadcast_color_is_accepted(cheap_tracker, frames):
    depth = _depth(frames)
    color = np.broadcast_to(np.array([30, 60, 200], np.uint8), (H, W, 3))
    assert color.strides[0] == 0
    cheap_tracker.reset()
    cheap_tracker.track(depth, color)


def test_no_color(cheap_tracker, cheap_options, frames):
    # the object is found by its colour: without a colour image the library refuses the frame
    with pytest.raises(ValueError, match="colour"):
        cheap_tracker.track(_depth(frames))
    opts = cheap_options.copy()
    opts.input.object.colors = []
    r = hotrack.Tracker.create(opts).track(_depth(frames))
    assert r.status in list(hotrack.TrackStatus.__members__.values())


def test_track_frame_wrong_size(cheap_tracker):
    small = hotrack.RgbdFrame(np.zeros((10, 10), np.uint16))
    with pytest.raises(ValueError, match="does not match the camera"):
        cheap_tracker.track_frame(small)


def test_rgbd_frame_from_arrays(frames):
    depth, color = _depth(frames), _color(frames)
    f = hotrack.RgbdFrame(np.asfortranarray(depth), color, depth_scale_mm=0.5, index=7)
    assert (f.width, f.height, f.has_color, f.index) == (W, H, True, 7)
    np.testing.assert_array_equal(f.depth, depth)
    np.testing.assert_array_equal(f.color, color)
    f.depth[0, 0] = 1234  # a writable view into the frame
    assert f.depth[0, 0] == 1234
    with pytest.raises(ValueError, match="uint16"):
        hotrack.RgbdFrame(depth.astype(np.float32))
    with pytest.raises(ValueError, match="color"):
        hotrack.RgbdFrame(depth, color[:, :, :2])


def test_frame_views_outlive_frame(source):
    depth = source.read(0).depth  # the frame object itself is gone after this line
    assert depth.shape == (H, W) and depth.dtype == np.uint16
    assert int(depth.max()) > 0


def test_sequence_writer_bad_arrays(tmp_path, info, frames):
    depth, color = _depth(frames), _color(frames)
    w = hotrack.SequenceWriter.create(str(tmp_path / "s"), info)
    with pytest.raises(ValueError, match="uint16"):
        w.write(depth.astype(np.int32), color)
    with pytest.raises(ValueError, match="does not match the camera"):
        w.write(depth[:100], color[:100])
    with pytest.raises(ValueError, match="labels"):
        w.write(depth, color, labels=np.zeros((H, W), np.uint16))
    with pytest.raises(ValueError, match="labels"):
        w.write(depth, color, labels=np.zeros((H, W - 1), np.uint8))
    w.write(depth, color, labels=np.zeros((H, W), np.uint8))
    w.finish()


def test_contiguous_rows_are_not_copied(frames):
    depth, color = _depth(frames), _color(frames)
    in_place = hotrack._hotrack._frame_arrays_in_place
    assert in_place(depth, color) == (True, True)
    assert in_place(_crop_of_larger(depth), _crop_of_larger(color)) == (True, True)
    assert in_place(_read_only(depth), _read_only(color)) == (True, True)
    assert in_place(np.asfortranarray(depth), np.asfortranarray(color)) == (False, False)
    assert in_place(_negative_strides(depth), _negative_strides(color)) == (False, False)
    assert in_place(_column_strided(depth), _column_strided(color)) == (False, False)
    assert in_place(_unaligned_copy(depth), None) == (False, None)

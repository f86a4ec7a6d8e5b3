"""Tracking from Python gives the same tracked.csv as `hotrack track`, the synth API writes the
same sequence as `hotrack synth`, and the error measure agrees with `hotrack eval`."""

import csv
import filecmp
import json
import os
import subprocess

import numpy as np
import pytest

import hotrack


def _rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def test_tracked_csv_equals_cli(cli, sequence_dir, tmp_path):
    out = tmp_path / "cli"
    subprocess.run([cli, "track", sequence_dir, "--out", str(out), "--overlay-every", "0",
                    "--quiet"], check=True, capture_output=True)
    py_csv = str(tmp_path / "py_tracked.csv")
    results = hotrack.track_sequence(sequence_dir, tracked_csv=py_csv)
    assert len(results) == 20
    cli_rows, py_rows = _rows(out / "tracked.csv"), _rows(py_csv)
    header = cli_rows[0]
    assert py_rows[0] == header
    assert len(py_rows) == len(cli_rows) == 21
    timing = {i for i, name in enumerate(header) if name.startswith("ms_")}
    assert timing, header
    compared = 0
    for r_cli, r_py in zip(cli_rows[1:], py_rows[1:]):
        for i, name in enumerate(header):
            if i in timing:
                continue
            assert r_py[i] == r_cli[i], f"frame {r_cli[0]} column {name}: {r_py[i]} != {r_cli[i]}"
            compared += 1
    assert compared >= 20 * 80  # every column but the ms_ timings
    tracked = sum(1 for r in results if r.tracked)
    assert tracked >= 15, [r.status_name for r in results]
    # the results themselves hold the numbers the CSV was written from
    last = results[-1]
    row = cli_rows[-1]
    thumb = [float(row[header.index(c)]) for c in ("thumb_x", "thumb_y", "thumb_z")]
    np.testing.assert_allclose(last.fingertips[0], thumb, atol=5e-4)

    # the error measure agrees with `hotrack eval`
    summary = tmp_path / "eval.json"
    subprocess.run([cli, "eval", sequence_dir, str(out / "tracked.csv"), "--json", str(summary)],
                   check=True, capture_output=True)
    expected = json.loads(summary.read_text())
    ev = hotrack.evaluate_tracked(sequence_dir, py_csv)
    assert ev.combined.mean_mm == pytest.approx(expected["combined_mm"], abs=1e-9)
    assert ev.fingertips.mean_mm == pytest.approx(expected["fingertips_mm"], abs=1e-9)
    t, f = ev.curve_arrays()
    assert f[list(t).index(30.0)] == pytest.approx(expected["fraction_below_mm"]["30"], abs=1e-9)


def test_synth_equals_cli(cli, sequence_dir, tmp_path):
    out = tmp_path / "bench"
    subprocess.run([cli, "synth", "benchmark", "--out", str(out), "--frames", "20"], check=True,
                   capture_output=True)
    cli_dir = out / "Rigid"
    for sub in ("depth", "color", "labels"):
        names = sorted(os.listdir(cli_dir / sub))
        assert names == sorted(os.listdir(os.path.join(sequence_dir, sub)))
        match, mismatch, errors = filecmp.cmpfiles(cli_dir / sub, os.path.join(sequence_dir, sub),
                                                   names, shallow=False)
        assert not mismatch and not errors, (sub, mismatch, errors)
    assert filecmp.cmp(cli_dir / "groundtruth.csv",
                       os.path.join(sequence_dir, "groundtruth.csv"), shallow=False)

"""granrheo.sweep (a dict spec, resumable, the index as a DataFrame or a dict of arrays) and
granrheo.network.analyse (the numbers of `granrheo network`)."""
import csv
import sys

import numpy
import pytest

import granrheo
from granrheo import network


def spec_of(smoke):
    smoke["output.snapshot_strain"] = 0.0
    return {"scene": smoke, "grid": {"drive.inertial_number": [0.05, 0.1]}}


def test_sweep_of_a_dict_and_resume(smoke, tmp_path, monkeypatch):
    index = granrheo.sweep(spec_of(smoke), jobs=2, threads=1, out=tmp_path / "s")
    status = list(index["status"])
    assert status == ["done", "done"]
    mu = numpy.asarray(index["mu"], dtype=float)
    assert ((0.2 < mu) & (mu < 0.8)).all()
    # without pandas: a dict of numpy arrays; the finished points are not rerun
    monkeypatch.setitem(sys.modules, "pandas", None)
    again = granrheo.sweep(spec_of(smoke), jobs=2, threads=1, out=tmp_path / "s")
    assert isinstance(again, dict) and isinstance(again["mu"], numpy.ndarray)
    numpy.testing.assert_array_equal(again["mu"], mu)


def test_sweep_bad_point_fails_before_running(smoke, tmp_path):
    spec = {"scene": smoke, "grid": {"drive.inertial_numbr": [0.05]}}
    with pytest.raises(granrheo.InputError) as e:
        granrheo.sweep(spec, out=tmp_path / "bad")
    assert "inertial_numbr" in str(e.value)
    with pytest.raises(granrheo.InputError):
        granrheo.sweep({"scene": smoke, "grid": {"drive.inertial_number": [0.1]}})  # no output folder


def test_network_equals_the_cli(smoke_run, cli, tmp_path):
    got = network.analyse(smoke_run)
    assert got["snapshots"] >= 1 and got["contacts"] > 0
    cli("network", smoke_run.path, "--no-plot", "--output", tmp_path / "net")
    row = next(csv.DictReader(open(tmp_path / "net.csv")))
    for name in ("mean_force", "coordination", "fabric_anisotropy"):
        v = got["values"][name]
        assert v["mean"] == pytest.approx(float(row[name]), rel=1e-7), name  # the CSV has 8 digits
    assert got["values"]["mean_force"]["unit"] == "N"
    h = got["histograms"]["linear"]
    assert len(h["edges"]) == len(h["density"]) + 1
    assert got["normal_forces"].shape == (got["contacts"],)
    assert network.analyse(smoke_run.path)["values"]["coordination"]["mean"] == got["values"]["coordination"]["mean"]

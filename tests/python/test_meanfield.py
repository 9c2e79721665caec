"""granrheo.meanfield: vectorised over numpy arrays, and the same numbers as `granrheo meanfield`."""
import csv
import pathlib
import re

import numpy
import pytest

import granrheo
from granrheo import meanfield

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_onset_equals_the_cli(cli):
    line = [l for l in cli("meanfield", "onset", "--transition-width", "0.1", "--soft", "1e-5").splitlines()
            if l.startswith("onset:")][0]
    printed = dict(re.findall(r"(\w+)=(\S+)", line))
    o = meanfield.Model(transition_width=0.1).onset(soft=1e-5)
    assert o["phi_dst"] == pytest.approx(float(printed["phi_dst"]), rel=1e-9)   # printed to 10 digits
    assert o["gamma_c"] == pytest.approx(float(printed["gamma_c"]), rel=1e-9)
    assert o["phi_dst_error"] == 0.0 and o["rheology"] == "paper"


def test_onset_with_measured_forces_carries_errors(cli):
    # the measured F0(I) of fig5 quick with the paper's laws: errors from its covariance
    # (the cell's own laws too take 20 s a call; tests/cli covers them)
    forces = str(ROOT / "docs" / "figures" / "quick" / "forces.toml")
    line = [l for l in cli("meanfield", "onset", "--transition-width", "0.1", "--forces", forces,
                           "--forces-use", "mean_force").splitlines() if l.startswith("onset:")][0]
    printed = dict(re.findall(r"(\w+)=(\S+)", line))
    o = meanfield.onset(transition_width=0.1, forces=forces, forces_use="mean_force")
    assert o["phi_dst"] == pytest.approx(float(printed["phi_dst"]), rel=1e-9)
    assert o["phi_dst_error"] == pytest.approx(float(printed["phi_dst_error"]), rel=1e-8)
    assert o["phi_dst_error"] > 0


def test_own_rheology_file():
    rheology = str(ROOT / "docs" / "figures" / "quick" / "rheology.toml")
    own, paper = meanfield.Model(rheology=rheology), meanfield.Model()
    assert "fig4 quick" in own.description
    # the quick cell's phi_c(mu_p = 0.7) lies below the paper's fit (docs/figures.md)
    assert own.coulombian_volume_fraction(0.0, 0.7) < paper.coulombian_volume_fraction(0.0, 0.7) - 0.005


def test_pressure_imposed_equals_the_cli(cli, tmp_path):
    out = tmp_path / "p.csv"
    cli("meanfield", "pressure", "--transition-width", "0.1", "--force-ratio", "0.1,2", "--i-min", "1e-3",
        "--i-max", "0.5", "--points", "7", "--csv", out)
    rows = list(csv.DictReader(open(out)))
    i = numpy.array([float(r["inertial_number"]) for r in rows])
    x = numpy.array([float(r["force_ratio"]) for r in rows])
    got = meanfield.Model(transition_width=0.1).pressure_imposed(i, x)
    for name in ("effective_friction", "friction", "volume_fraction"):
        numpy.testing.assert_allclose(got[name], [float(r[name]) for r in rows], rtol=1e-10)


def test_vectorised_shapes():
    m = meanfield.Model(transition_width=0.1)
    i = numpy.logspace(-3, -0.5, 12).reshape(3, 4)
    assert m.friction(i, 0.5).shape == (3, 4)
    assert m.effective_friction(i[:, :1], numpy.array([0.1, 1.0, 10.0])).shape == (3, 3)
    assert isinstance(m.volume_fraction(0.1, 1.0), float)
    # Eq. (1)'s limits: every contact above F* when F*/(P d^2) is small (mu2), below it when large (mu1)
    assert m.effective_friction(1e-3, 1e-4) == pytest.approx(0.7, abs=1e-3)
    assert m.effective_friction(1e-3, 1e4) == pytest.approx(0.2, abs=1e-3)
    mu = m.coulombian_friction(0.1, numpy.array([0.2, 0.7]))
    assert mu.shape == (2,) and mu[0] < mu[1]


def test_flow_curve_is_s_shaped_above_the_onset():
    m = meanfield.Model(transition_width=0.1)
    phi = m.onset(soft=1e-5)["phi_dst"]
    below, above = m.flow_curve(phi - 0.01, soft=1e-5), m.flow_curve(phi + 0.003, soft=1e-5)
    assert below["branches"] == 1 and below["jump"] is None
    assert above["branches"] == 3 and above["jump"]["shear_rate_up"] > 0
    n = len(above["shear_rate"])
    assert above["pressure"].shape == (n,) and above["stable"].dtype == bool and (~above["stable"]).any()


def test_bad_option_is_an_input_error():
    with pytest.raises(granrheo.InputError) as e:
        meanfield.Model(mu1=0.8, mu2=0.7)
    assert e.value.key == "mu1"
    with pytest.raises(granrheo.InputError):
        meanfield.Model(forces_use="everything", forces=None)

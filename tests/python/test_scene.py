"""granrheo.Scene: dotted keys, inline tables, unset, to_toml, and the CLI's validation as
granrheo.InputError (a ValueError) with .key, .value and .allowed."""
import numpy
import pytest

import granrheo


def test_dotted_keys_read_and_write(smoke):
    assert smoke["friction.mu"] == 0.5
    assert smoke["cell.lx_d"] == 6
    smoke["friction.mu"] = 0.2
    assert smoke["friction.mu"] == 0.2
    smoke["drive.inertial_number"] = 0.05
    assert "inertial_number = 0.05" in smoke.to_toml()
    assert smoke.overrides == ["friction.mu=0.2", "drive.inertial_number=0.05"]


def test_inline_table_replaces_the_table(smoke):
    smoke["friction"] = {"law": "tanh", "mu1": 0.2, "mu2": 0.7, "critical_force_pd2": 1.0, "transition_width_ratio": 0.1}
    f = smoke["friction"]
    assert isinstance(f, dict) and f["law"] == "tanh" and f["mu2"] == 0.7
    assert "friction.mu" not in smoke  # the whole table was replaced


def test_numpy_values_and_dict_order(smoke):
    smoke["friction.mu"] = numpy.float64(0.3)
    smoke["cell.lx_d"] = numpy.int64(7)
    assert smoke["friction.mu"] == 0.3 and smoke["cell.lx_d"] == 7
    smoke["friction"] = {"law": "tanh", "mu1": numpy.float32(0.25), "mu2": 0.7, "critical_force_pd2": 1, "transition_width_ratio": 0.1}
    assert smoke["friction.mu1"] == 0.25
    text = smoke.overrides[-1]
    assert text.startswith("friction={") and "'mu1' = 0.25" in text  # float32 0.25 is exact
    assert [text.index(k) for k in ("law", "mu1", "mu2", "critical")] == sorted(text.index(k) for k in ("law", "mu1", "mu2", "critical"))


def test_unset_and_missing(smoke):
    smoke.unset("run.transient_strain")
    with pytest.raises(KeyError):
        smoke["no.such.key"]
    assert "friction.law" in smoke


def test_from_toml_round_trip(smoke):
    again = granrheo.Scene.from_toml(smoke.to_toml())
    keys = lambda s: [l for l in s.to_toml().splitlines() if not l.startswith("#")]  # comments name the source
    assert keys(again) == keys(smoke)


def test_unknown_key_names_it(smoke):
    with pytest.raises(granrheo.InputError) as e:
        smoke["friction.muu"] = 0.3
    assert isinstance(e.value, ValueError)
    assert e.value.key == "friction.muu"
    assert e.value.allowed == "friction.mu"  # the suggestion
    assert "friction.muu" in str(e.value)
    assert smoke["friction.mu"] == 0.5  # nothing changed


def test_out_of_range_names_key_value_and_allowed(smoke):
    with pytest.raises(granrheo.InputError) as e:
        smoke["friction.mu"] = -1.0
    assert e.value.key == "friction.mu"
    assert e.value.value == "-1"  # as the reader shows it
    assert e.value.allowed and ">= 0" in e.value.allowed


def test_wrong_type_and_bad_choice(smoke):
    with pytest.raises(granrheo.InputError) as e:
        smoke["drive.pressure"] = "high"
    assert e.value.key == "drive.pressure" and e.value.allowed == "a number"
    with pytest.raises(granrheo.InputError) as e:
        smoke["friction.law"] = "sticky"
    assert e.value.key == "friction.law" and "tanh" in e.value.allowed


def test_unsupported_python_value(smoke):
    with pytest.raises(granrheo.InputError) as e:
        smoke["friction.mu"] = object()
    assert e.value.key == "friction.mu"


def test_missing_file():
    with pytest.raises(granrheo.InputError) as e:
        granrheo.Scene.load("/nonexistent/scene.toml")
    assert "/nonexistent/scene.toml" in str(e.value)

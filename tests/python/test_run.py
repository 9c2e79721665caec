"""granrheo.run and granrheo.read: the same mu as the CLI bit for bit on the same scene and
threads, the same values read back, numpy arrays of the right shapes and units, Ctrl-C and a
raising progress callable leave the interrupted file, as the CLI does."""
import os
import signal
import threading

import numpy
import pytest

import granrheo


def test_python_run_equals_cli_bit_for_bit(smoke_run, smoke_path, cli, tmp_path):
    out = tmp_path / "cli.h5"
    cli("run", smoke_path, "--quiet", "--set", "threads=2", "--set", f"output.file=\"{out}\"")
    by_cli = granrheo.read(str(out))
    for name in ("mu", "volume_fraction", "inertial_number", "pressure"):
        assert smoke_run[name].mean == by_cli[name].mean, name
        assert smoke_run[name].error == by_cli[name].error, name
    numpy.testing.assert_array_equal(smoke_run.series["shear_stress_top"], by_cli.series["shear_stress_top"])


def test_read_gives_the_same_values(smoke_run):
    again = granrheo.read(smoke_run.path)
    assert set(again) == set(smoke_run)
    for name, v in smoke_run.items():
        assert again[name].mean == v.mean and again[name].error == v.error and again[name].unit == v.unit
    for name, column in smoke_run.series.items():
        numpy.testing.assert_array_equal(again.series[name], column)
    numpy.testing.assert_array_equal(again.final_state.position, smoke_run.final_state.position)
    assert again.scene["friction.mu"] == 0.5
    assert again.status == "complete" and smoke_run.status == "complete"


def test_arrays_have_shapes_and_units(smoke_run):
    r = smoke_run
    assert r["pressure"].unit == "Pa" and r["mu"].unit == "-"
    assert 0.2 < r["mu"].mean < 0.8 and 0.5 < r["volume_fraction"].mean < 0.65
    lengths = {len(c) for c in r.series.values()}
    assert len(lengths) == 1 and lengths.pop() > 50
    assert set(r.series) == set(r.series_units) and r.series_units["strain"] == "-"
    assert all(c.dtype == numpy.float64 and c.ndim == 1 for c in r.series.values())
    p = r.profile
    assert p["z"].ndim == 1 and all(len(v) == len(p["z"]) for v in p.values())
    assert 0 < p["z"][0] < p["z"][-1] < 0.01  # [m]: a 7 d gap of 1 mm grains
    s = r.final_state
    n = len(s)
    assert s.position.shape == (n, 3) and s.velocity.shape == (n, 3) and s.angular_velocity.shape == (n, 3)
    assert s.radius.shape == (n,) and s.id.dtype == numpy.uint32 and set(numpy.unique(s.body)) == {0, 1, 2}
    assert numpy.allclose(s.radius, 0.5e-3)  # [m]
    assert r.cost["steps"] > 0 and r.cost["wall_seconds"] > 0
    assert len(r.snapshots) == r.snapshot_count >= 1


def test_snapshots_are_read_when_asked(smoke_run):
    from_file = granrheo.read(smoke_run.path)
    assert len(from_file.snapshots) == len(smoke_run.snapshots)
    a, b = from_file.snapshots[-1], smoke_run.snapshots[-1]
    numpy.testing.assert_array_equal(a.position, b.position)
    c = a.contacts
    m = len(c["i"])
    assert m > 0 and c["branch"].shape == (m, 3) and c["force"].shape == (m, 3)
    assert c["normal_force"].shape == (m,) and (c["normal_force"] > -1e-3).all()  # [N], damping may pull a little
    with pytest.raises(IndexError):
        from_file.snapshots[len(from_file.snapshots)]


def long_scene(smoke, tmp_path):
    smoke["run.strain"] = 200.0
    smoke["output.snapshot_strain"] = 0.0
    smoke["output.file"] = str(tmp_path / "long.h5")
    return smoke


def test_ctrl_c_writes_the_interrupted_file(smoke, tmp_path):
    scene = long_scene(smoke, tmp_path)
    timer = threading.Timer(3.0, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as e:
            granrheo.run(scene, threads=1)
    finally:
        timer.cancel()
    assert "interrupted" in str(e.value)
    partial = tmp_path / "long.interrupted.h5"
    assert partial.exists() and (tmp_path / "long.checkpoint.h5").exists()
    assert not (tmp_path / "long.h5").exists()
    assert granrheo.read(str(partial)).status == "interrupted"
    # Python's own handler is back: a later SIGINT is a KeyboardInterrupt at once
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(1000):
            pass


def test_a_raising_progress_callable_stops_the_run(smoke, tmp_path):
    scene = long_scene(smoke, tmp_path)
    scene["run.progress_seconds"] = 0.2
    seen = []

    def progress(p):
        seen.append(p)
        if p.stage == "shear" and p.strain > 0.05:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        granrheo.run(scene, progress=progress, threads=1)
    assert any(p.stage == "shear" for p in seen)
    assert (tmp_path / "long.interrupted.h5").exists()
    # the stop request is not left behind for the next run
    scene["run.transient_strain"] = 0.0
    scene["run.strain"] = 0.3
    scene["run.sample_strain"] = 0.005
    scene["output.file"] = str(tmp_path / "after.h5")
    assert granrheo.run(scene, threads=1).status == "complete"


def test_a_bad_output_folder_fails_before_running(smoke):
    with pytest.raises(granrheo.InputError) as e:
        granrheo.run(smoke, output="/nonexistent/x.h5")
    assert e.value.key == "output.file"


def test_a_run_prints_nothing(smoke, tmp_path, capfd):
    smoke["run.transient_strain"] = 0.05
    smoke["run.strain"] = 0.2
    smoke["run.sample_strain"] = 0.005
    smoke["run.progress_seconds"] = 0.01  # progress lines exist, but only for a callable
    granrheo.run(smoke, threads=1, output=str(tmp_path / "quiet.h5"))
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_the_gil_is_released_while_running(smoke, tmp_path):
    smoke["run.transient_strain"] = 0.05
    smoke["run.strain"] = 0.3
    smoke["run.sample_strain"] = 0.005
    ticks, done = [0], threading.Event()

    def count():
        while not done.is_set():
            ticks[0] += 1

    t = threading.Thread(target=count)
    t.start()
    try:
        before = ticks[0]
        r = granrheo.run(smoke, threads=1, output=str(tmp_path / "gil.h5"))
        during = ticks[0] - before
    finally:
        done.set()
        t.join()
    # the thread ran while the grains moved (holding the GIL, it could not: a few ticks at most)
    assert r.status == "complete" and during > 100000, during

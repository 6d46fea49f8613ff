"""The Python module gannet (README, "Python"): it loads, runs a case to the same files as
`gannet run`, steps it, lends its state without copies and raises gannet's errors."""
import filecmp
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import gannet

SOURCE = Path(os.environ.get("GANNET_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("GANNET_BINARY", "gannet")
CASES = SOURCE / "cases"


def gannet_run(*args):
    return subprocess.run([BINARY, "run", *args], capture_output=True, text=True)


def test_the_module_is_the_program_s_version():
    out = subprocess.run([BINARY, "--version"], capture_output=True, text=True).stdout
    assert gannet.__version__ in out and gannet.commit in out


@pytest.mark.parametrize("case,end", [("jet_plate.toml", 0.003), ("bird_flap.toml", 4e-4)])
def test_a_run_from_python_writes_what_gannet_run_writes(tmp_path, case, end):
    sets = {"time.end": end, "output.progress": False}
    gannet.Simulation(gannet.load_case(CASES / case, set=sets), out=tmp_path / "py").run()
    r = gannet_run(str(CASES / case), "--set", f"time.end={end}", "--set",
                   "output.progress=false", "--out", str(tmp_path / "cli"))
    assert r.returncode == 0, r.stderr
    for name in ["history.csv", "fragments.csv", "fluid.pvd"]:
        assert filecmp.cmp(tmp_path / "py" / name, tmp_path / "cli" / name, shallow=False), name
    frames = sorted(p.name for p in (tmp_path / "cli" / "vtk").iterdir())
    assert frames == sorted(p.name for p in (tmp_path / "py" / "vtk").iterdir())
    for name in frames:
        assert filecmp.cmp(tmp_path / "py" / "vtk" / name, tmp_path / "cli" / "vtk" / name,
                           shallow=False), name


def test_stepping_gives_the_history_of_a_whole_run():
    case = gannet.load_case(CASES / "jet_plate.toml", set={"time.end": 0.002})
    whole = gannet.Simulation(case).run().history
    sim = gannet.Simulation(case)
    steps = 0
    while sim.ongoing:
        report = sim.step()
        steps += 1
        assert report["step"] == steps and report["time"] == sim.time
    assert sim.steps == steps == len(whole["t"]) - 1
    stepped = sim.history
    assert list(stepped) == list(whole)
    for column in whole:
        assert np.array_equal(stepped[column], whole[column]), column
    assert sim.history_frame().shape == (steps + 1, len(whole))


def test_without_out_nothing_is_written(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    gannet.Simulation(gannet.load_case(CASES / "jet_plate.toml", set={"time.end": 5e-4})).run()
    assert list(tmp_path.iterdir()) == []


def test_the_state_is_lent_without_copies():
    sim = gannet.Simulation(gannet.load_case(CASES / "jet_plate.toml", set={"time.end": 1e-3}))
    sim.step()
    p = sim.particles
    assert len(p) == sim.history["particles"][-1]
    assert np.shares_memory(p.x, sim.particles.x)  # two reads, one buffer
    assert not p.x.flags.writeable and not p.x.flags.owndata
    assert p.id.dtype == np.uint64 and len(np.unique(p.id)) == len(p)
    tri = sim.triangles
    assert tri.shape == (sim.history["elements"][-1], 3) and not tri.flags.owndata
    assert tri.max() < len(p) + len(sim.targets["plate"].x)
    plate = sim.targets["plate"]
    assert np.isclose(plate.fy.sum(), plate.report["fy"], rtol=1e-12)
    assert np.all(plate.y == 0.0)


def test_overrides_are_those_of_set():
    case = gannet.load_case(CASES / "bird_plate_hemi.toml", set={
        "body.bird.velocity": [0, -50], "fluid.wall_condition": "free_slip",
        "output.progress": False, "time.dt": 4e-5})
    lines = case.to_toml().splitlines()
    for line in ["velocity = [0.0, -50.0]  # m/s", 'wall_condition = "free_slip"',
                 "dt = 4e-05  # s", "scaling_velocity = 50.0  # m/s"]:  # "auto": the new speed
        assert line in lines, line
    assert gannet.toml_value(np.array([1.5, 2])) == "[1.5, 2.0]"
    with pytest.raises(TypeError):
        gannet.toml_value({"a": 1})


def test_errors_are_python_exceptions_with_the_command_line_s_message(tmp_path):
    bad = tmp_path / "bad.toml"
    text = (CASES / "jet_plate.toml").read_text()
    bad.write_text(text.replace("spacing = 1.0e-3", "spacing = -1.0e-3", 1))
    with pytest.raises(gannet.InputError) as e:
        gannet.load_case(bad)
    r = gannet_run(str(bad), "--out", str(tmp_path / "out"))
    assert r.returncode == 2
    assert f"gannet: error: {e.value}" in r.stderr
    line = next(i for i, l in enumerate(bad.read_text().splitlines(), 1) if "-1.0e-3" in l)
    assert f"{bad}:{line}" in str(e.value) and e.value.key == "fluid.spacing"
    assert isinstance(e.value, ValueError)
    with pytest.raises(gannet.InputError, match="body.bird.velocity"):
        gannet.load_case(CASES / "bird_plate_hemi.toml", set={"body.bird.velocity": "fast"})


def test_a_target_must_give_every_method():
    class Half(gannet.Target):
        def name(self):
            return "half"

    case = gannet.load_case(CASES / "jet_plate.toml")
    with pytest.raises(TypeError, match="wall"):
        gannet.Simulation(case, targets=[Half()])
    with pytest.raises(TypeError, match="gannet.Target"):
        gannet.Simulation(case, targets=[object()])

"""The Python target's two checks (README, "Python"): the spring plate's frequency in vacuum
against sqrt(k/m), and the momentum balance of the bird on it against the C++ rigid plate's."""
import math
import os
import subprocess
from pathlib import Path

import numpy as np

import gannet
from bird_on_spring import HERE, PLATE, bird_on_spring, momentum_balance
from spring_plate import SpringPlate

SOURCE = Path(os.environ.get("GANNET_SOURCE_DIR", HERE.parent.parent))


def test_frequency_in_vacuum_is_sqrt_k_over_m():
    # The bird at rest, 0.2 m above the plate: no load reaches it. The plate starts 1 mm up and
    # swings for five periods of 2 ms, at the case's dt of 20 us (63 steps a period).
    case = gannet.load_case(HERE / "bird_on_spring.toml", set={
        "body.bird.velocity": [0.0, 0.0], "body.bird.tip": [0.0, 0.2],
        "fluid.scaling_velocity": 100.0, "time.dt": 2e-5, "time.end": 0.01})
    plate = SpringPlate("spring", spacing=6e-3, u0=1e-3, **PLATE)
    h = gannet.Simulation(case, targets=[plate]).run().history
    t, u = h["t"], h["spring.uy"]
    assert np.all(h["spring.fy"] == 0.0)
    # Upward zero crossings, linearly interpolated: one a period.
    up = [t[i] - u[i] * (t[i + 1] - t[i]) / (u[i + 1] - u[i])
          for i in range(len(u) - 1) if u[i] < 0.0 <= u[i + 1]]
    assert len(up) >= 4
    measured = (len(up) - 1) / (up[-1] - up[0])
    expected = math.sqrt(PLATE["stiffness"] / PLATE["mass"]) / (2 * math.pi)
    assert abs(measured / expected - 1.0) < 0.01, (measured, expected)


def test_bird_on_the_spring_plate_keeps_momentum_as_the_rigid_plate_does():
    spring = momentum_balance(bird_on_spring())
    rigid = gannet.Simulation(gannet.load_case(SOURCE / "cases" / "bird_plate_hemi.toml")).run()
    # The bookkeeping study's tolerance (docs/validation.md): 1% of the bird's momentum.
    assert abs(spring - 1.0) < 0.01, spring
    assert abs(momentum_balance(rigid, "plate") - 1.0) < 0.01
    assert rigid.history["plate.fy"].min() < 0.0


def test_a_run_with_a_python_target_is_not_resumed_by_the_command_line(tmp_path):
    bird_on_spring(out=tmp_path / "run", set={"time.end": 2e-4})
    assert (tmp_path / "run" / "history.csv").is_file()
    binary = os.environ.get("GANNET_BINARY", "gannet")
    r = subprocess.run([binary, "run", "--resume", str(tmp_path / "run")], capture_output=True,
                       text=True)
    assert r.returncode == 2
    assert "added" in r.stderr and "Python target" in r.stderr

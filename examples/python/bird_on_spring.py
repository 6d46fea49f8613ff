"""The hemispherical bird of cases/bird_plate_hemi.toml at 100 m/s on a steel plate (0.8 m x
20 mm, 124.8 kg/m) on a spring of 500 Hz, the plate written in Python (spring_plate.py).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/bird_on_spring.py [OUT]

writes what `gannet run --out OUT` writes (without OUT, nothing) and prints the plate's peak
force and displacement and the run's momentum balance.
"""
import math
import sys
from pathlib import Path

import gannet
from spring_plate import SpringPlate

HERE = Path(__file__).resolve().parent
PLATE = dict(x0=-0.4, x1=0.4, top=0.0, thickness=0.02, mass=124.8,
             stiffness=124.8 * (2 * math.pi * 500.0) ** 2)


def bird_on_spring(out=None, set=None, **plate):  # noqa: A002  (as load_case's)
    """The coupled run, to its end: bird_on_spring.toml with the spring plate added."""
    case = gannet.load_case(HERE / "bird_on_spring.toml", set=set)
    target = SpringPlate("spring", spacing=6e-3, **(PLATE | plate))
    return gannet.Simulation(case, out=out, targets=[target]).run()


def momentum_balance(sim, target="spring"):
    """(the impulse on the target + the fluid's momentum at the end) / its momentum at the
    start, along the bird's motion (-y): 1 when the target took what the fluid lost."""
    h = sim.history
    impulse = -(h[target + ".fy"][1:] * h["dt"][1:]).sum()
    return (impulse - h["momentum_y"][-1]) / -h["momentum_y"][0]


if __name__ == "__main__":
    sim = bird_on_spring(out=sys.argv[1] if len(sys.argv) > 1 else None)
    h = sim.history
    print(f"peak force on the plate {-h['spring.fy'].min() / 1e3:.4g} kN/m, peak displacement "
          f"{-h['spring.uy'].min() * 1e3:.3f} mm, momentum balance {momentum_balance(sim):.4f}")

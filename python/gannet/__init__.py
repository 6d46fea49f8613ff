"""gannet from Python: load a case, run or step it, read its state, add targets written in Python.

    import gannet
    case = gannet.load_case("cases/bird_plate_hemi.toml", set={"body.bird.velocity": [0, -50]})
    sim = gannet.Simulation(case, out="run")   # writes what `gannet run --out run` writes
    sim.run()
    sim.history["center.p"]                    # NumPy arrays, one per history.csv column

Every value is SI. The README's "Python" section describes the module; examples/python/ holds a
target written in Python.
"""

import math as _math

from ._core import (  # noqa: F401  (re-exported)
    Case,
    EnvironmentError,
    InputError,
    NumericalError,
    Outline,
    Wall,
    __version__,
    commit,
)
from . import _core

__all__ = [
    "Case", "EnvironmentError", "InputError", "NumericalError", "Outline", "Simulation",
    "Target", "Wall", "load_case", "toml_value", "__version__", "commit",
]


def toml_value(value):
    """The TOML text of a Python value, as --set takes it: numbers, booleans, strings, lists."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if _math.isnan(value):
            return "nan"
        if _math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"')
        return '"' + escaped + '"'
    if hasattr(value, "tolist"):  # a NumPy array or scalar
        return toml_value(value.tolist())
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    raise TypeError(f"a --set value must be a number, a boolean, a string or a list, "
                    f"not {type(value).__name__}")


def load_case(path=None, set=None):  # noqa: A002  (the --set of the command line)
    """Reads and resolves a case file as `gannet run CASE --set ...` does.

    path: the case file; None for the built-in default case (bird_leading_edge).
    set: {"dotted.key": value}, applied in order, as --set dotted.key=value.
    Raises gannet.InputError with the file, line, key and fix, as the command line prints them.
    """
    overrides = [f"{k}={toml_value(v)}" for k, v in (set or {}).items()]
    return _core._load_case(None if path is None else str(path), overrides)


class Target:
    """A target written in Python: subclass it and give every method below (SI units).

    The methods are those of gannet's C++ interface (structure/target.hpp); gannet calls them
    from its coupling loop. Arrays are NumPy arrays lent for the call only.
    """

    def name(self):
        """The target's unique name: history.csv's columns are <name>.<report key>."""
        raise NotImplementedError

    def wall(self):
        """A gannet.Wall: its nodes' positions (m) and velocities (m/s) at t^{n+1}, in order
        along its surface; the node count never changes. closed=True: clockwise, the last node
        joins the first."""
        raise NotImplementedError

    def set_loads(self, fx, fy):
        """The fluid's force on each wall node, in wall() order, N/m."""
        raise NotImplementedError

    def recover_penetration(self, x0, y0, x, y, clearance):
        """Puts the fluid points that crossed the wall during the step (x0, y0 at t^n; x, y at
        t^{n+1}, writable) back on the fluid side, clearance (m) off the wall. Returns how many
        it moved. gannet.Outline.push_out_inside does it for a closed wall."""
        raise NotImplementedError

    def advance(self, dt):
        """Advances the target by dt (s) under the last loads."""
        raise NotImplementedError

    def save_state(self):
        """Saves the state at t^n (implicit coupling and retried steps restore it)."""
        raise NotImplementedError

    def restore_state(self):
        """Restores the last saved state."""
        raise NotImplementedError

    def write_state(self):
        """The state between two steps, as bytes, for a checkpoint."""
        raise NotImplementedError

    def read_state(self, data):
        """Reads what write_state() returned."""
        raise NotImplementedError

    def report(self):
        """A dict of what it reports for history.csv, always the same keys in the same order:
        "fx" and "fy" (N/m) for the momentum balance, displacements (m), energies (J/m)."""
        raise NotImplementedError


_TARGET_METHODS = ("name", "wall", "set_loads", "recover_penetration", "advance", "save_state",
                   "restore_state", "write_state", "read_state", "report")


class _Particles:
    """The particles as NumPy views (x, y, vx, vy, p, id, mass), valid until the next step."""

    def __init__(self, arrays):
        self.__dict__.update(arrays)

    def __len__(self):
        return len(self.x)


class _TargetState:
    """A target's wall (x, y, vx, vy) and loads (fx, fy, p) as NumPy views, and its report."""

    def __init__(self, fields):
        self.__dict__.update(fields)


class Simulation:
    """A run of a case: Simulation(case, out="DIR") writes what `gannet run --out DIR` writes;
    without out, nothing. targets: gannet.Target objects, added after the case's targets.

    step() advances one accepted step and returns what it did; run() goes to the end. A
    numerical failure that smaller steps do not cure raises gannet.NumericalError, after writing
    the last good state.
    """

    def __init__(self, case, out=None, targets=(), progress=False):
        if isinstance(case, str) or hasattr(case, "__fspath__"):
            case = load_case(case)
        for t in targets:
            if not isinstance(t, Target):
                raise TypeError(f"targets must be gannet.Target objects, not {type(t).__name__}")
            missing = [m for m in _TARGET_METHODS if getattr(type(t), m) is getattr(Target, m)]
            if missing:
                raise TypeError(f"{type(t).__name__} must define every method of gannet.Target; "
                                f"it lacks {', '.join(missing)}")
        self._sim = _core._Simulation(case, None if out is None else str(out), list(targets),
                                      progress)
        self._targets = list(targets)  # they live as long as the simulation

    def step(self):
        """One accepted step: a dict of step, time, dt, retries, picard_iterations,
        coupling_iterations, coupling_residual, penetrations."""
        return self._sim.step()

    def run(self):
        """Steps to the end time (Ctrl-C stops between two steps)."""
        self._sim.run()
        return self

    @property
    def time(self):
        """The simulated time, s."""
        return self._sim.time

    @property
    def steps(self):
        """The accepted steps so far."""
        return self._sim.steps

    @property
    def ongoing(self):
        """True while the end time is not reached."""
        return self._sim.ongoing

    @property
    def case(self):
        return self._sim.case

    @property
    def particles(self):
        """The particles now: NumPy views of x, y (m), vx, vy (m/s), p (Pa), id, mass (kg/m),
        without copies. They are valid until the next step: copy what you keep."""
        return _Particles(self._sim._particles())

    @property
    def triangles(self):
        """The mesh's triangles now, an (n, 3) view of node indices: below len(particles) a
        particle, above it a wall node (the targets' walls in order). Valid until the next step."""
        return self._sim._triangles()

    @property
    def targets(self):
        """Each target's wall, loads and report now, by name."""
        return {t["name"]: _TargetState(t) for t in self._sim._targets()}

    @property
    def history(self):
        """history.csv's columns so far, a NumPy array each (copies)."""
        return self._sim._history()

    def history_frame(self):
        """The history as a pandas DataFrame (needs pandas: Debian's python3-pandas)."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("history_frame() needs pandas (apt-get install python3-pandas); "
                              "Simulation.history gives the same columns as NumPy arrays") from e
        return pandas.DataFrame(self.history)

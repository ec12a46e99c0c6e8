"""JSBSim loop cost: a JSBSim scenario through the runner against its parts, in one process.

Scenario part (issue 5, item 8): the scenario (default ``scenarios/jsbsim/paper-npa.yaml`` if
it exists, else ``scenarios/paper/npa.yaml`` flown on JSBSim) runs through
:func:`harness.runner.run_scenario`; the control law's calls (``control``, ``notify_fault``) are
timed inside that very run by a timing proxy around the law, handed to the runner; then the same
number of bare ``fdm.run()`` steps is timed on a fresh trimmed plant. Medians of five runs after a
warm-up, BLAS pinned to one thread.
``overhead_ratio_in_run`` uses JSBSim's ``run()`` calls timed inside the scenario run instead
(interleaved with the controller they take about twice as long as alone).
``overhead_ratio = (wall − bare − controller) / (bare + controller)`` is what the harness adds
(adapter, recorder, envelope checks, diagnosis); ``realtime_factor`` is simulated time over wall
time. Targets (issue 5): overhead ≤ 10 %, ≥ 50× real time.

Micro part, all on the same trimmed DC-8 and the same number of 1/120 s steps:

- ``bare``: ``fdm.run()`` alone;
- ``step``: ``JSBSimPlant.step`` (three cached property-node writes + ``run()``);
- ``step_x``: ``step`` plus reading the stability-axis state ``plant.x`` every step (the runner
  reads it once per control period, so this is an upper bound);
- property access: one read through ``fdm["name"]`` against a cached ``FGPropertyNode``.

Usage: ``python benchmarks/jsbsim_loop.py [--scenario FILE] [--steps N] [--json]``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

from harness.plants.jsbsim import PLANT_DT_S, JSBSimPlant
from harness.specs import ActuatorSpec

ACT = (ActuatorSpec(0.35, 0.5),) * 3
_ROOT = Path(__file__).resolve().parent.parent


def _default_scenario() -> Path:
    own = _ROOT / "scenarios" / "jsbsim" / "paper-npa.yaml"
    return own if own.exists() else _ROOT / "scenarios" / "paper" / "npa.yaml"


class _TimedLaw:
    """Delegates to the law; accumulates the wall time of its calls."""

    def __init__(self, law) -> None:
        self._law = law
        self.elapsed_s = 0.0
        self.calls = 0

    def control(self, *args, **kwargs):
        t = time.perf_counter()
        try:
            return self._law.control(*args, **kwargs)
        finally:
            self.elapsed_s += time.perf_counter() - t
            self.calls += 1

    def notify_fault(self, *args, **kwargs):
        t = time.perf_counter()
        try:
            return self._law.notify_fault(*args, **kwargs)
        finally:
            self.elapsed_s += time.perf_counter() - t

    # the runner reads these every period: plain properties, not the slow __getattr__ path
    G = property(lambda self: self._law.G)
    phase = property(lambda self: self._law.phase)

    def __getattr__(self, name):
        return getattr(self._law, name)


class _RunTimedPlant(JSBSimPlant):
    """A JSBSim plant that also times each bare ``fdm.run()`` call inside the scenario run."""

    run_s = 0.0

    def advance(self, cmd_rad, n_steps: int) -> None:
        c0, c1, c2 = self._cmd_nodes
        d0, d1, d2 = (float(c) for c in cmd_rad)
        c0.set_double_value(d0)
        c1.set_double_value(d1)
        c2.set_double_value(d2)
        run, clock = self.fdm.run, time.perf_counter
        for _ in range(n_steps):
            t = clock()
            run()
            self.run_s += clock() - t


def measure_scenario(path: Path, repeat: int = 5) -> dict:
    """Wall time of one JSBSim scenario, its controller time and the bare JSBSim steps.

    Each quantity is the median of ``repeat`` measurements after one warm-up run (the first run
    of a process pays for imports, caches and page faults).
    """
    from aircraft import dc8
    from harness.runner import build_law, run_scenario
    from harness.scenario import load_scenario, with_plant

    sc = with_plant(load_scenario(path), "jsbsim")
    model = dc8.cruise(sc.aircraft_path()).sdc_model(sc.model.sdc_variant)
    walls, ctrls, bares, in_runs = [], [], [], []
    result = None
    for i in range(repeat + 1):
        law = _TimedLaw(build_law(sc, model))
        plant = _RunTimedPlant(dt_s=sc.plant.dt_s)
        result = run_scenario(sc, progress=False, law=law, plant=plant)
        if i == 0:
            continue  # warm-up
        walls.append(result.wall_s)
        ctrls.append(law.elapsed_s)
        in_runs.append(plant.run_s)
        calls = law.calls
    steps = round(sc.duration_s / sc.plant.dt_s)
    for _ in range(repeat):
        p = JSBSimPlant(dt_s=sc.plant.dt_s)
        p.initialize(p.x_trim, p.trim.u_rad, ACT)
        t = time.perf_counter()
        for _ in range(steps):
            p.fdm.run()
        bares.append(time.perf_counter() - t)
        p.close()
    wall, ctrl, bare = (statistics.median(v) for v in (walls, ctrls, bares))
    in_run = statistics.median(in_runs)
    # the harness's own work: the same run with a free open-loop input instead of the law
    from harness.openloop import Doublet, OpenLoopInputs

    free = [
        run_scenario(sc, progress=False, law=OpenLoopInputs(Doublet("aileron", 0.0))).wall_s
        for _ in range(repeat)
    ]
    harness_alone = max(statistics.median(free) - bare, 0.0)
    return {
        "scenario": str(path),
        "status": result.status,
        "duration_s": sc.duration_s,
        "plant_steps": steps,
        "controller_calls": calls,
        "repeat": repeat,
        "wall_s": wall,
        "bare_jsbsim_s": bare,
        "controller_s": ctrl,
        "harness_s": wall - bare - ctrl,
        "overhead_ratio": (wall - bare - ctrl) / (bare + ctrl),
        "jsbsim_in_run_s": in_run,
        "overhead_ratio_in_run": (wall - in_run - ctrl) / (in_run + ctrl),
        "harness_alone_s": harness_alone,
        "harness_alone_ratio": harness_alone / (bare + ctrl),
        "realtime_factor": sc.duration_s / wall,
    }


def _fresh() -> JSBSimPlant:
    p = JSBSimPlant()
    p.initialize(p.x_trim, p.trim.u_rad, ACT)
    return p


def measure(steps: int) -> dict:
    out = {"steps": steps, "dt_s": PLANT_DT_S}
    p = _fresh()
    t = time.perf_counter()
    for _ in range(steps):
        p.fdm.run()
    out["bare_s"] = time.perf_counter() - t
    p.close()

    p = _fresh()
    u = p.trim.u_rad
    t = time.perf_counter()
    for _ in range(steps):
        p.step(u)
    out["step_s"] = time.perf_counter() - t
    p.close()

    p = _fresh()
    t = time.perf_counter()
    for _ in range(steps):
        p.step(u)
        p.x  # noqa: B018 - the read is what is timed
    out["step_x_s"] = time.perf_counter() - t

    n = 100_000
    name = "velocities/u-fps"
    node = p.fdm.get_property_manager().get_node(name)
    t = time.perf_counter()
    for _ in range(n):
        p.fdm[name]
    out["read_by_name_us"] = 1e6 * (time.perf_counter() - t) / n
    t = time.perf_counter()
    for _ in range(n):
        node.get_double_value()
    out["read_by_node_us"] = 1e6 * (time.perf_counter() - t) / n
    p.close()

    for key in ("bare", "step", "step_x"):
        out[f"{key}_steps_per_s"] = steps / out[f"{key}_s"]
        out[f"{key}_realtime_factor"] = steps * PLANT_DT_S / out[f"{key}_s"]
    out["step_over_bare"] = out["step_s"] / out["bare_s"]
    out["step_x_over_bare"] = out["step_x_s"] / out["bare_s"]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--scenario", type=Path, default=None, help="scenario file (flown on JSBSim)"
    )
    parser.add_argument("--steps", type=int, default=60_000, help="steps per micro measurement")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args()
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):  # BLAS threads only add jitter to 8x8 problems
        sc = measure_scenario(args.scenario or _default_scenario())
        r = measure(args.steps)
    if args.json:
        print(json.dumps({**sc, "micro": r}, indent=2))
        return
    print(
        f"{Path(sc['scenario']).name} on JSBSim ({sc['duration_s']:.0f} s, {sc['plant_steps']} "
        f"steps, status {sc['status']}): wall {sc['wall_s']:.3f} s = bare JSBSim "
        f"{sc['bare_jsbsim_s']:.3f} s + controller {sc['controller_s']:.3f} s "
        f"({sc['controller_calls']} calls) + harness {sc['harness_s']:.3f} s"
    )
    print(
        f"  overhead ratio {sc['overhead_ratio']:.3f} (target <= 0.10), "
        f"{sc['realtime_factor']:.1f}x real time (target >= 50)"
    )
    print(
        f"  with JSBSim's run() timed inside the run ({sc['jsbsim_in_run_s']:.3f} s): "
        f"overhead ratio {sc['overhead_ratio_in_run']:.3f}"
    )
    print(
        f"  harness alone (open-loop run minus bare JSBSim) {sc['harness_alone_s']:.3f} s = "
        f"{sc['harness_alone_ratio']:.3f} of bare + controller; the rest of the overhead is the "
        f"controller and JSBSim slowing each other when interleaved"
    )
    print(f"{r['steps']} steps of {r['dt_s']:.6f} s ({r['steps'] * r['dt_s']:.0f} s simulated)")
    for key, label in (("bare", "bare run()"), ("step", "plant.step"), ("step_x", "step + x")):
        print(
            f"  {label:<12} {r[key + '_s']:7.3f} s  {r[key + '_steps_per_s']:9.0f} steps/s  "
            f"{r[key + '_realtime_factor']:6.0f}x real time"
        )
    print(f"  step / bare = {r['step_over_bare']:.3f}, step+x / bare = {r['step_x_over_bare']:.3f}")
    print(
        f"  property read: by name {r['read_by_name_us']:.3f} us, "
        f"cached node {r['read_by_node_us']:.3f} us"
    )


if __name__ == "__main__":
    main()

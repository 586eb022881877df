"""A tank rolled harmonically about G: the built-in sloshing run until the coupled ship exists.

Built-in data: the de Kat (1996) MARIN tanker compartment (validation README): 31.76 m wide,
82.50 m long, floor 5.20 m above the keel, KG of the ship 10.0 m, so the floor lies 4.80 m below G.
"""
import math
import time
from dataclasses import dataclass

import numpy as np

from scipy.interpolate import CubicSpline

from ship.constants import GRAVITY, RHO_SEA
from sloshing import Glimm1D, HarmonicRoll, TankMotion
from sloshing.periods import swe_first_mode_period

from coupling.dynamics.fluids import Tank


# de Kat's compartment as a tank across the ship (m): 31.76 m wide, 82.50 m long, 20.87 m from
# floor to lid (depth 26.07 m less the floor's 5.20 m above the keel), the floor 5.20 m above the
# keel and G at KG 10.0 m (G is the origin of ship axes); filled 4 m, the resonant case (a forced
# run takes its own fill_depth).
DEKAT_COMPARTMENT = Tank(breadth=31.76, length=82.50, height=20.87, floor_z=5.20 - 10.0,
                         fill_depth=4.0, name="de Kat compartment")


def quasi_static_roll_moment(solver, volume, roll):
    """Roll moment about G (N m per m, +roll sense) of water whose surface stays horizontal at
    each roll angle: the solver's own hydrostatic state (plane, or wedge when part of the floor is
    dry) and its loads, so it is exact for the discretised tank. Evaluated on 61 angles across the
    range of ``roll`` (rad) and interpolated (cubic), as it depends on the angle only."""
    roll = np.asarray(roll, dtype=float)
    low, high = float(roll.min()), float(roll.max())
    if high - low < 1e-12:
        angles = np.array([low])
    else:
        angles = np.linspace(low, high, 61)
    moments = []
    for angle in angles:
        motion = TankMotion(roll=float(angle))
        depth, velocity = solver.hydrostatic_state(volume=volume, motion=motion)
        moments.append(solver.loads(depth, velocity, motion)[2])
    if angles.size == 1:
        return np.full_like(roll, moments[0])
    return CubicSpline(angles, moments)(roll)


def harmonic_amplitude(time_s, signal, period):
    """Amplitude of the first harmonic at the given period (least squares with a mean)."""
    omega = 2.0 * math.pi / period
    basis = np.column_stack([np.cos(omega * time_s), np.sin(omega * time_s),
                             np.ones_like(time_s)])
    coefficients, *_ = np.linalg.lstsq(basis, signal, rcond=None)
    return float(math.hypot(coefficients[0], coefficients[1]))


@dataclass(frozen=True)
class ForcedRollResult:
    roll_amplitude: float           # rad
    period: float                   # s
    fill_depth: float               # m
    moment_first_harmonic: float    # N m per m of tank length
    moment_peak: float              # N m per m, half the peak-to-peak over the analysed periods
    quasi_static_first_harmonic: float  # N m per m
    steps: int
    max_courant: float
    volume: float                   # m^3 per m
    volume_added: float             # m^3 per m, net correction over the run
    wall_time: float                # s
    simulated_time: float           # s


def forced_roll_run(compartment=DEKAT_COMPARTMENT, fill_depth=4.0, roll_amplitude=math.radians(3),
                    period=None, n_periods=20, analysed_periods=5, n_cells=128, g=GRAVITY,
                    density=RHO_SEA, sequence_start=1):
    """Roll the compartment harmonically about G (smooth start over two periods) and return the
    roll moment of the water. ``period`` None: the shallow-water first sloshing mode."""
    if period is None:
        period = swe_first_mode_period(compartment.breadth, fill_depth, g)
    solver = Glimm1D(n_cells, compartment.breadth, g=g, floor_z=compartment.floor_z,
                     sequence_start=sequence_start, density=density)
    depth, velocity = solver.hydrostatic_state(fill_depth=fill_depth)
    motion = HarmonicRoll(roll_amplitude, period, ramp_time=2.0 * period)
    samples_per_period = 200
    times = np.linspace(0.0, n_periods * period, n_periods * samples_per_period + 1)
    # Compile (or load from numba's cache) before timing, so the real-time factor is the solver's.
    warm_up = Glimm1D(8, compartment.breadth, g=g, floor_z=compartment.floor_z)
    warm_up.solve(np.full(8, fill_depth), np.zeros(8), [0.0, 1e-3], motion)
    started = time.perf_counter()
    history = solver.solve(depth, velocity, times, motion)
    wall_time = time.perf_counter() - started
    window = times >= (n_periods - analysed_periods) * period - 1e-9
    moment = history.roll_moment[window]
    roll = motion.table(times[window])[:, 1]
    quasi_static = quasi_static_roll_moment(solver, fill_depth * compartment.breadth, roll)
    return ForcedRollResult(
        roll_amplitude=roll_amplitude, period=period, fill_depth=fill_depth,
        moment_first_harmonic=harmonic_amplitude(times[window], moment, period),
        moment_peak=0.5 * float(moment.max() - moment.min()),
        quasi_static_first_harmonic=harmonic_amplitude(times[window], quasi_static, period),
        steps=solver.steps, max_courant=solver.max_courant, volume=float(history.volume[-1]),
        volume_added=solver.volume_added, wall_time=wall_time, simulated_time=float(times[-1]))

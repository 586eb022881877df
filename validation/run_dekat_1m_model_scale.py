"""de Kat (1996) 1 m roll decay: does model-scale bed friction or the other reading of the loading
condition give the measured period (~11 s at first, falling toward 10 s)?

Reference: de Kat (1996), MARIN tests of a 1:82.5 Froude-scaled model of a 200 kDWT tanker
(Lpp 310.2 m, B 47.2 m, T 16 m, 202,600 t, KG 10 m, GM 9.5 m, intact roll period 10 s) with an
amidships compartment 82.5 m long, 31.76 m wide, floor 5.2 m above the keel, filled 1 m. The
measured 1 m decay from 10 deg is monotonic, its period ~11 s at first falling toward 10 s. The
built-in case ``dekat-1m`` (swe1d, inviscid) gives 9.7-10.0 s from the first cycle on
(validation/README.md, "1 m"). Two hypotheses, each run as a coupled sway-heave-roll decay from
10 deg (the built-in case's), 300 s, 128 cells, alone and together:

(a) laminar bed friction at model scale. In the model the 1 m layer is 1000/82.5 = 12.1 mm deep
    and the water is real water, nu_m = 1.0e-6 m2/s. Froude scaling keeps g and maps lengths by
    s = 82.5, times and velocities by sqrt(s), accelerations by 1; only viscosity fails to scale.
    The laminar film drag of the depth-averaged momentum equation, 3 nu v / h^2, is an
    acceleration, so the model's drag is reproduced at full scale when
        3 nu_f v_f / h_f^2 = 3 nu_f sqrt(s) v_m / (s^2 h_m^2) = 3 nu_m v_m / h_m^2,
    i.e. nu_f = nu_m s^(3/2) = 1.0e-6 x 82.5^1.5 = 7.49e-4 m2/s (the model's Reynolds number
    v_m h_m / nu_m = v_f h_f / nu_f is then the full-scale one too). 3 nu v / h^2 is the steady
    (Poiseuille) film law; in a flow oscillating at the roll frequency omega the viscous layer
    is only the Stokes thickness delta = sqrt(2 nu / omega) deep (0.6 mm in the 12 mm model
    layer, 0.05 m of the 1 m full-scale one), and its in-phase bed stress per unit depth,
    sqrt(nu omega / 2) v / h, is that of a film law with nu_eq = h sqrt(nu omega / 2) / 3 =
    5.1e-3 m2/s at full scale (omega = 2 pi / 10 s): 6.8 times the steady law's. Both are run,
    "(a)" with the steady law and "(a) Stokes" with nu_eq, the upper end of laminar drag.
    Laminar or not: heeled to 10 deg the 1 m layer is a 3.35 m deep wedge over 19 m of the
    floor (the rest dry), released like a dam break; the runs give mass-weighted rms speeds up
    to 4.4 m/s and 7.5 m/s where the layer is at least 0.5 m deep (full scale; 0.49 and
    0.83 m/s in the model). The Stokes-layer Reynolds number v delta / nu is then 290-490,
    laminar to transitional (oscillatory boundary layers turn turbulent near 550: Jensen,
    Sumer & Fredsoe 1989), while the depth Reynolds number v h / nu ~ 6,000 would be turbulent
    in a steady layer: laminar drag is plausible, not certain. A Manning case covers a
    turbulent bed: a smooth model-basin tank (perspex, painted steel), n_m = 0.010 s/m^(1/3);
    Manning's drag g n^2 |v| v / h^(4/3) is an acceleration, so n_f = n_m s^(1/6) =
    0.021 s/m^(1/3) (a rough-turbulent law: an upper estimate, not a model of a 12 mm layer).
    Last, a very strong film drag (nu = 1 m2/s, drag rate 3 nu / h^2 = 3 1/s, five times the
    roll frequency) shows where friction leads: to the water locked to the tank, the frozen
    model.
(b) the loading condition. The library adds the water to the ship's own 202,600 t at KG 10 m
    (``FluidCase``/``ShipCase``: ship.mass_kg is the ship without tank water;
    docs/conventions.md), so the loaded ship displaces 205,290 t and floats at 16.21 m. Here the
    alternative: de Kat's 202,600 t INCLUDES the water (2,686 t at 1 m), and his KG 10 m is the
    loaded ship's with the water counted as solid. So the ship's own mass is 202,600 t - 2,686 t
    = 199,914 t and its own KG is (202,600 t x 10 m - 2,686 t x 5.7 m) / 199,914 t = 10.058 m
    (water centroid 5.2 + 0.5 m above the keel); the loaded ship floats at 16.00 m. The ship's
    roll inertia is sized, as the library does, for the 10 s intact period of the ship without
    the water (the water, frozen, would add about 1 % to it). The case key
    ship.loading = "water-included" (``coupling.case.own_mass_and_kg``).

For every run: the periods of cycles 1 and 2 (release to the second positive extremum, and the
next full cycle, from the half-cycle peaks of ``ship.analyse_decay``), the mean period of cycles
3-6, the first four up-crossing periods (as validation/README.md reports them), the roll
amplitude two cycles after release, and whether the half-cycle peaks fall monotonically.
"Reproduced" means cycle 1 >= 10.5 s and cycles 3-6 shorter than cycle 1. The quasi-static and
frozen models of the baseline and of (b) are printed as references.

Result (first run, 128 cells): neither hypothesis moves the period. Every friction case and
the other loading keep cycle 1 at 9.93-9.94 s, cycle 2 at 9.74-9.75 s and cycles 3-6 at
9.87 s (baseline 9.93, 9.75, 9.87 s); the roll two cycles after release changes from 4.54 deg
by -0.08 to +0.04 deg. The very strong drag gives 9.96-9.99 s, the frozen model's 9.93-9.96 s:
bed friction can only lock the water to the tank, never give the level surface that the
quasi-static model (10.43-10.61 s) needs to lengthen the period. The other loading changes the
loaded GM by 0.01 m and the periods by <= 0.01 s.

Cost: 14 coupled decays of 300 s at 0.05 s, 1-5 s each, about 40 s on one core.
Run:  .venv/bin/python validation/run_dekat_1m_model_scale.py
"""
import argparse
import logging
import math
import time

import numpy as np

from coupling.case import load_case, with_overrides
from coupling.dynamics.coupled import CoupledShip, simulate_coupled
from coupling.run.build import fluids_for, prepare
from coupling.run.analysis import amplitude_after_cycles
from ship import ShipState, analyse_decay

SCALE = 82.5
NU_MODEL = 1.0e-6                          # m2/s, water at 20 C in the model tank
NU_FULL = NU_MODEL * SCALE ** 1.5          # m2/s, the same laminar drag at full scale
ROLL_OMEGA = 2.0 * math.pi / 10.0          # rad/s, intact roll frequency
FILL = 1.0                                 # m
NU_STOKES = FILL * math.sqrt(NU_FULL * ROLL_OMEGA / 2.0) / 3.0   # m2/s, oscillatory layer
MANNING_MODEL = 0.010                      # s/m^(1/3), smooth model-basin tank
MANNING_FULL = MANNING_MODEL * SCALE ** (1.0 / 6.0)
NU_LOCKING = 1.0                           # m2/s, drag rate 3 1/s: water locked to the tank
LATER_CYCLES = (3, 6)                      # the "later" cycles averaged, 1-based, inclusive


def water_included(case):
    """(b): the case read with ship.loading = "water-included" (its mass and KG those of the
    loaded ship with the water counted as solid); returns that case and the water mass (kg)."""
    water = sum(t.density_kg_m3 * t.breadth_m * t.length_m * t.fill_depth_m for t in case.tanks)
    return with_overrides(case, ship__loading="water-included"), water


def loading_lines(label, case):
    """The loaded ship's particulars: displacement, draft, KG and GM with the water solid and
    with the free-surface correction rho l b^3 / 12 / Delta."""
    prepared = prepare(case)
    model = prepared.strip.model
    tanks = prepared.tanks
    water = sum(t.mass for t in tanks)
    total = model.mass + water
    keel_g = model.vcg                 # the ship's own KG
    kg = (model.mass * keel_g + sum(t.mass * (keel_g + t.floor_z + 0.5 * t.fill_depth)
                                    for t in tanks)) / total
    upright = model.hull.upright(total, kg)
    correction = sum(t.density * t.length * t.breadth ** 3 / 12.0 for t in tanks) / total
    return (f"  {label:34s} ship {model.mass / 1e6:9.3f} kt at KG {keel_g:6.3f} m, loaded "
            f"{total / 1e6:9.3f} kt, draft {model.draft:6.3f} m, KG {kg:6.3f} m, "
            f"GM solid {upright['GM']:5.3f} m, GM - free surface {upright['GM'] - correction:5.3f}"
            f" m, roll inertia {model.roll_inertia:.4e} kg m2")


def decay(case):
    """The case's decay (the coupled loop of coupling.run.scenario.run_decay, without an archive),
    with the water's speeds over the first two roll cycles (t <= 20 s): the largest
    mass-weighted rms speed sqrt(sum h u^2 / sum h) and the largest cell speed where the layer
    is at least half the fill deep (m/s; nan for models without a velocity field)."""
    d = case.decay
    prepared = prepare(case)
    fluids = fluids_for(prepared)
    coupled = CoupledShip(prepared.strip.model, fluids, d.time_step_s,
                          ShipState(roll=math.radians(d.roll0_deg)))
    speeds = [math.nan, math.nan]

    def on_record(t, state, loads, volume, energy):
        depth = getattr(fluids[0], "depth", None)
        if t > 20.0 or depth is None:
            return
        velocity = fluids[0].velocity
        rms = math.sqrt(float(np.sum(depth * velocity ** 2) / np.sum(depth)))
        deep = depth >= 0.5 * fluids[0].tank.fill_depth
        fastest = float(np.max(np.abs(velocity[deep]))) if np.any(deep) else 0.0
        speeds[0] = rms if math.isnan(speeds[0]) else max(speeds[0], rms)
        speeds[1] = fastest if math.isnan(speeds[1]) else max(speeds[1], fastest)

    history = simulate_coupled(coupled, d.duration_s, d.record_every, None, on_record)
    return analyse_decay(history.time, history.state[:, 2]), speeds, history.status


def cycle_periods(analysis):
    """Full-cycle periods from the half-cycle peaks: cycle 1 from release (t = 0, a positive
    extremum) to the second positive extremum, then extremum to extremum of the same sign."""
    positive = np.concatenate([[0.0], analysis.peak_times[1::2]])
    return np.diff(positive)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", type=int, default=128, help="cells across the tank (128)")
    parser.add_argument("--duration", type=float, default=300.0, help="s (default 300)")
    args = parser.parse_args()
    logging.basicConfig(level=logging.ERROR, format="%(levelname)s: %(message)s")

    base = with_overrides(load_case("dekat-1m"), fluid__cells=args.cells,
                          decay__duration_s=args.duration)
    alternative, water = water_included(base)

    def friction(case, nu=0.0, manning=0.0, cells=None):
        return with_overrides(case, fluid__laminar_viscosity_m2_s=nu,
                              fluid__manning_s_m13=manning, fluid__cells=cells)

    runs = [
        ("baseline (water added, inviscid)", base),
        (f"(a) laminar nu = {NU_FULL:.3g}", friction(base, NU_FULL)),
        (f"(a) Stokes nu_eq = {NU_STOKES:.3g}", friction(base, NU_STOKES)),
        (f"(a) Manning n = {MANNING_FULL:.3f}", friction(base, manning=MANNING_FULL)),
        (f"(a) laminar nu = {NU_FULL:.3g}, 256 cells",
         friction(base, NU_FULL, cells=2 * args.cells)),
        (f"friction limit nu = {NU_LOCKING:g}", friction(base, NU_LOCKING)),
        ("(b) water included", alternative),
        ("(a)+(b) laminar", friction(alternative, NU_FULL)),
        ("(a)+(b) Stokes", friction(alternative, NU_STOKES)),
        ("(a)+(b) Manning", friction(alternative, manning=MANNING_FULL)),
        ("baseline quasi-static", with_overrides(base, fluid__model="quasi-static")),
        ("baseline frozen", with_overrides(base, fluid__model="frozen")),
        ("(b) quasi-static", with_overrides(alternative, fluid__model="quasi-static")),
        ("(b) frozen", with_overrides(alternative, fluid__model="frozen")),
    ]

    print(f"de Kat (1996) 1 m decay from {base.decay.roll0_deg:g} deg, {args.duration:g} s, "
          f"swe1d {args.cells} cells unless stated; scale 1:{SCALE:g}, model layer "
          f"{1000 * FILL / SCALE:.1f} mm")
    print(f"  nu_full = nu_model s^1.5 = {NU_FULL:.4g} m2/s; Stokes-layer equivalent "
          f"nu_eq = h sqrt(nu omega/2)/3 = {NU_STOKES:.4g} m2/s (delta = "
          f"{math.sqrt(2 * NU_FULL / ROLL_OMEGA):.3f} m full scale); Manning n_full = "
          f"n_model s^(1/6) = {MANNING_FULL:.4f} s/m^(1/3); water {water / 1e6:.3f} kt")
    print("loading:")
    print(loading_lines("baseline (water added)", base))
    print(loading_lines("(b) water included in 202,600 t", alternative))
    lo, hi = LATER_CYCLES
    print(f"\n{'run (nu m2/s, n s/m^1/3)':40s} {'cyc1 s':>6s} {'cyc2 s':>6s} "
          f"{f'cyc{lo}-{hi} s':>8s} {'up-crossing periods s':>23s} {'2 cyc deg':>9s} "
          f"{'monot.':>6s} {'u m/s: rms max':>14s} {'reproduced':>10s} {'wall s':>6s}")
    baseline_first = None
    for label, case in runs:
        start = time.perf_counter()
        analysis, (rms, fastest), status = decay(case)
        wall = time.perf_counter() - start
        cycles = cycle_periods(analysis)
        later = float(np.mean(cycles[lo - 1:hi])) if cycles.size >= hi else math.nan
        peaks = np.degrees(analysis.peaks)
        monotonic = bool(np.all(np.diff(peaks[:12]) < 0.0))
        reproduced = cycles[0] >= 10.5 and later < cycles[0]
        if baseline_first is None:
            baseline_first = cycles[0]
        speed = f"{rms:5.2f} {fastest:5.2f}" if case.fluid.model == "swe1d" else f"{'-':>11s}"
        print(f"{label:40s} {cycles[0]:6.2f} {cycles[1]:6.2f} {later:8.2f} "
              f"{' '.join(f'{p:5.2f}' for p in analysis.periods[:4]):>23s} "
              f"{math.degrees(amplitude_after_cycles(analysis)):9.2f} "
              f"{'yes' if monotonic else 'no':>6s}    {speed} "
              f"{'yes' if reproduced else 'no':>10s} {wall:6.1f}"
              + ("" if status.startswith("done") else f"  status: {status}"))
    print("\ncyc1: release to the second positive extremum; cyc2: the next cycle; "
          f"cyc{lo}-{hi}: their mean; up-crossing periods as in validation/README.md; "
          "2 cyc: |roll| two cycles after release; monot.: first 12 half-cycle peaks falling; "
          "u: in the first 20 s the largest mass-weighted rms speed and the largest cell speed "
          "where h >= 0.5 m (full scale; / sqrt(82.5) at model scale); reproduced: cyc1 >= "
          "10.5 s and later cycles shorter (measured ~11 s falling "
          "toward 10 s).")


if __name__ == "__main__":
    main()

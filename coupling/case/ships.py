"""The built-in ships a case can name (``[ship] builtin = ...``): the de Kat tanker's keys."""
from ship import builtin_hull
from ship.dekat import BILGE_DECREMENT_N_PER_DEG, PUBLISHED


def _dekat_ship():
    """The built-in de Kat tanker's ship keys, from ship.dekat (one place for its numbers)."""
    # The equivalent hull on the published Lpp (ship.seed_hulls: meets Delta, T, B, D and GM
    # 9.50 m at KG 10.0 m), with radiation memory; the 261.8 m box of earlier releases stays
    # reachable as hull = "" with length_m = 261.8 (docs/ship-model.md).
    hull = builtin_hull("dekat-tanker")
    return dict(builtin="dekat-tanker", hull="dekat-tanker", radiation="memory",
                length_m=float(hull.length),
                breadth_m=PUBLISHED["breadth"][0], depth_m=PUBLISHED["depth"][0],
                bilge_radius_m=0.0, mass_kg=PUBLISHED["displacement"][0],
                vcg_m=PUBLISHED["vcg"][0], roll_period_s=PUBLISHED["roll_period"][0],
                coefficient_period_s=PUBLISHED["roll_period"][0],
                viscous_decrement_per_deg=BILGE_DECREMENT_N_PER_DEG, panels=64)


DEKAT_SHIP = _dekat_ship()
BUILTIN_SHIPS = {"dekat-tanker": DEKAT_SHIP}

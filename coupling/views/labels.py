"""What an archive's plots, animation and CSV header call its water models."""
from coupling.case import CaseError, parse_case, water_models


def archive_models(attributes):
    """The water models of a run or sweep from its archive's root ``attributes``: its
    ``water_models`` text; for an archive written before it was kept, the same words made from
    its stored case (every body's own model), else its ``fluid_model``."""
    if attributes.get("water_models"):
        return f"water: {attributes['water_models']}"
    try:
        stored = parse_case(attributes["case"], "archived case", run_limits=False)
        return f"water: {water_models(stored)}"
    except (KeyError, CaseError):
        return f"fluid model {attributes.get('fluid_model', '?')}"

"""The "allowed:" list of an unknown-key error is every key the case file accepts, taken from
the schema itself (its dataclasses and the input-only keys resolved on reading), so it cannot
drift from what the parser reads."""
import re
import tomllib
from importlib import resources

import pytest

from coupling.case import CaseError, builtin_cases, load_case, parse_case
from coupling.case.schema import CASE_KEYS, CASE_TABLES, INPUT_ONLY_KEYS, accepted_keys

# roro-s1 has every table: ship (a built-in hull), compartments, openings (with a
# discharge_preset), waves (with zero_crossing_period_s).
RORO = load_case("roro-s1").to_toml()


def _listed(message):
    return set(re.search(r"allowed: ([^)]*)\)", message).group(1).split(", "))


def _with_unknown_key(table):
    """The roro-s1 case with an unknown key in the first ``[table]`` / ``[[table]]``."""
    header = f"[[{table}]]\n" if table in ("tanks", "compartments", "openings") else \
        f"[{table}]\n"
    text = RORO if header in RORO else RORO + f"\n{header}"
    if table == "tanks" and header not in RORO:
        text = RORO + ("\n[[tanks]]\nbreadth_m = 4.0\nlength_m = 4.0\nheight_m = 2.0\n"
                       "floor_above_keel_m = 2.0\nfill_depth_m = 0.5\n")
    return text.replace(header, header + "no_such_key = 1\n", 1)


@pytest.mark.parametrize("table", list(CASE_TABLES))
def test_unknown_key_lists_every_accepted_key(table):
    with pytest.raises(CaseError) as error:
        parse_case(_with_unknown_key(table))
    message = str(error.value)
    assert message.startswith(f"{table}") and "no_such_key: unknown key" in message
    assert _listed(message) == set(accepted_keys(table))


def test_unknown_top_level_key_lists_every_table():
    with pytest.raises(CaseError) as error:
        parse_case("colour = 1\n" + RORO)
    assert _listed(str(error.value)) == set(CASE_KEYS)


@pytest.mark.parametrize("table, key, text", [
    ("waves", "zero_crossing_period_s",
     RORO.replace("peak_period_s = ", "zero_crossing_period_s = 6.0\nunused = ")),
    ("openings", "discharge_preset",
     RORO.replace("discharge_coefficient = 0.8\n", "discharge_preset = \"both-sides\"\n")),
    ("ship", "stations", load_case("box-flooding").to_toml().replace(
        "[ship]\n", "[ship]\n").replace("length_m = 40.0\nbreadth_m = 12.0\ndepth_m = 5.0\n", "")
     + "\n[[ship.stations]]\nx_m = -20.0\ny_m = [-6.0, 6.0, 6.0, -6.0]\nz_m = [0.0, 0.0, 5.0, 5.0]\n"
     + "\n[[ship.stations]]\nx_m = 20.0\ny_m = [-6.0, 6.0, 6.0, -6.0]\nz_m = [0.0, 0.0, 5.0, 5.0]\n"),
])
def test_every_input_only_key_is_listed_and_read(table, key, text):
    """A key the case file may give beyond the resolved case's fields is in the allowed list
    and the parser reads it (no "unknown key")."""
    assert key in accepted_keys(table) and key in INPUT_ONLY_KEYS[table]
    parse_case(text.replace("\nunused = ", "\n# "))


@pytest.mark.parametrize("table, key", [("waves", "zero_crossing_period_s"),
                                        ("openings", "discharge_preset"),
                                        ("ship", "stations")])
def test_unknown_key_error_names_the_input_only_keys(table, key):
    with pytest.raises(CaseError) as error:
        parse_case(_with_unknown_key(table))
    assert key in _listed(str(error.value))


@pytest.mark.parametrize("name", builtin_cases())
def test_every_key_a_built_in_case_file_writes_is_allowed(name):
    """The built-in case files, written by hand, are a reference independent of the schema:
    every key of every table they give is in that table's allowed list."""
    text = (resources.files("coupling.case") / "builtin" / f"{name}.toml").read_text()
    raw = tomllib.loads(text)
    assert set(raw) <= set(CASE_KEYS)
    for table, value in raw.items():
        for item in (value if isinstance(value, list) else [value]):
            if isinstance(item, dict):
                assert set(item) <= set(accepted_keys(table)), (name, table)

"""Argument checks shared by the Python entry points: one message names the field, the value and
what is allowed."""
import math


def finite(name, value, unit):
    """``value`` as a float; ValueError unless finite."""
    number = float(value)
    if not math.isfinite(number):
        raise ValueError(f"{name} = {number!r}: must be finite ({unit})")
    return number


def positive(name, value, unit):
    """``value`` as a float; ValueError unless finite and > 0."""
    number = float(value)
    if not (math.isfinite(number) and number > 0.0):
        raise ValueError(f"{name} = {number!r}: must be finite and > 0 {unit}")
    return number


def non_negative(name, value, unit):
    """``value`` as a float; ValueError unless finite and >= 0."""
    number = float(value)
    if not (math.isfinite(number) and number >= 0.0):
        raise ValueError(f"{name} = {number!r}: must be finite and >= 0 {unit}")
    return number

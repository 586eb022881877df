"""Tests of Glimm's sampling numbers, the generalised van der Corput sequence (sloshing.sequence).

Reference: Toro (2001) "Shock-capturing methods for free-surface shallow flows", section 7.3, and
docs/conventions.md: with (k1, k2) = (5, 3) the base-5 digits of n are each multiplied by 3
(mod 5) and mirrored about the radix point, theta_1..5 = 0.6, 0.2, 0.8, 0.4, 0.12.
All comparisons here are exact (the values are rationals with a power-of-k1 denominator, and a
single correctly rounded division yields the float nearest to them).
"""
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshing import van_der_corput

HYPOTHESIS = settings(max_examples=250, deadline=None)


def reference(n, k1=5, k2=3):
    """Exact rational value of the n-th number, digit by digit (independent of the kernel)."""
    value = Fraction(0)
    scale = Fraction(1, k1)
    while n > 0:
        n, digit = divmod(n, k1)
        value += (k2 * digit % k1) * scale
        scale /= k1
    return value


def test_first_five_numbers():
    # docs/conventions.md.  Exact equality: the kernel divides an integer numerator by an
    # integer power of 5 once, so the result is the float nearest to 3/5, 1/5, ... -- the same
    # float the literals 0.6, 0.2, ... denote.
    assert [van_der_corput(n) for n in range(1, 6)] == [0.6, 0.2, 0.8, 0.4, 0.12]


def test_start_is_zero():
    assert van_der_corput(0) == 0.0


def test_base_two_is_the_classical_sequence():
    # Reference: van der Corput (1935), base 2 with the identity permutation (k2 = 1).
    assert [van_der_corput(n, 2, 1) for n in range(1, 8)] == [
        0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875]


def test_first_625_are_all_multiples_of_1_625():
    # n = 0..5**4 - 1 runs over every 4-digit base-5 string, and digit-wise multiplication by 3
    # is a bijection mod 5, so the values are {j / 625 : j = 0..624}, each once (exact floats:
    # j/625 and the kernel's numerator/5**d are correctly rounded divisions of equal rationals).
    values = sorted(van_der_corput(n) for n in range(625))
    assert values == [j / 625 for j in range(625)]


@HYPOTHESIS
@given(n=st.integers(min_value=0, max_value=5 ** 22 - 1))
def test_matches_exact_rational(n):
    # Below 5**22 both the numerator and the denominator 5**d (d <= 22) are exact in float64
    # (5**22 < 2**53), so the one division is correctly rounded: equal to float(Fraction).
    value = van_der_corput(n)
    assert value == float(reference(n))
    assert 0.0 <= value < 1.0


@HYPOTHESIS
@given(k1=st.integers(min_value=2, max_value=1000), data=st.data())
def test_other_bases_match_exact_rational(k1, data):
    k2 = data.draw(st.integers(min_value=1, max_value=k1 - 1).filter(
        lambda k: np.gcd(k, k1) == 1), label="k2")
    # n <= 2**40 keeps k1**digits <= k1 * n < 2**53: exact integers, one rounding.
    n = data.draw(st.integers(min_value=0, max_value=2 ** 40), label="n")
    value = van_der_corput(n, k1, k2)
    assert value == float(reference(n, k1, k2))
    assert 0.0 <= value < 1.0


@HYPOTHESIS
@given(n=st.integers(min_value=0, max_value=2 ** 63 - 1))
def test_values_in_unit_interval_for_every_int64_index(n):
    # The documented contract: any n >= 0 gives a float in [0, 1).  The index is an int64 in the
    # kernel, so the whole int64 range must work (the sequence start is user input and is
    # stored in the archive).  Above 2**53 the numerator and denominator are rounded to float64
    # before the division, so allow 2 ulps (of 1.0) against the exact rational: abs=4.5e-16,
    # rel=0 (a [0, 1) quantity).
    value = van_der_corput(n)
    assert 0.0 <= value < 1.0
    assert value == pytest.approx(float(reference(n)), rel=0.0, abs=4.5e-16)


def test_index_5_pow_27():
    # Regression point of the above: n = 5**27 (28 base-5 digits) is 3 / 5**28 exactly.
    assert van_der_corput(5 ** 27) == pytest.approx(3 / 5 ** 28, rel=1e-15, abs=0.0)


def _floor_log(n, base):
    k = 0
    while n >= base:
        n //= base
        k += 1
    return k


def test_low_discrepancy_of_the_lower_half():
    # Bound tested: for N = 1..5**6,
    #     | #{1 <= n <= N : theta_n < 1/2} - N/2 |  <=  (k1 - 1)(floor(log_k1 N) + 1) + 1.
    # Proof (the classical van der Corput argument, valid for any digit permutation): split
    # n = 0..N-1 along the base-k1 digits of N into at most (k1-1)(floor(log_k1 N)+1) aligned
    # blocks of k1**m consecutive indices; in such a block the m low digits of n run over all
    # values and become the m leading digits of theta, so the block puts exactly one point in
    # each interval [j/k1**m, (j+1)/k1**m) and its count below 1/2 is off by less than 1.
    # Shifting to n = 1..N (drop n = 0, add n = N) moves the count by at most 1.  This is the
    # C log(N)/N discrepancy (C = (k1-1)/ln k1 asymptotically); a random sequence would violate
    # it already for N of a few hundred (fluctuations ~ sqrt(N)/2).
    k1 = 5
    below = 0
    worst = 0.0
    for n in range(1, 5 ** 6 + 1):
        below += van_der_corput(n) < 0.5
        excess = abs(below - n / 2)
        worst = max(worst, excess)
        assert excess <= (k1 - 1) * (_floor_log(n, k1) + 1) + 1, n
    # The bound is not vacuous: the excess does grow with log N.
    assert worst >= 2.0


def test_numpy_integers_accepted():
    assert van_der_corput(np.int64(3)) == 0.8
    assert van_der_corput(np.uint8(5), np.int32(5), np.int64(3)) == 0.12


@pytest.mark.parametrize("kwargs, name", [
    (dict(n=-1), "n"),
    (dict(n=-(2 ** 70)), "n"),
    (dict(n=1, k1=1, k2=1), "k1"),
    (dict(n=1, k1=0, k2=1), "k1"),
    (dict(n=1, k1=-5, k2=3), "k1"),
    (dict(n=1, k2=0), "k2"),
    (dict(n=1, k2=5), "k2"),
    (dict(n=1, k2=-3), "k2"),
    (dict(n=1, k2=8), "k2"),
    (dict(n=1, k1=4, k2=2), "k2"),     # not coprime: digit map not a bijection
    (dict(n=1, k1=6, k2=3), "k2"),
])
def test_invalid_arguments_raise_value_error(kwargs, name):
    with pytest.raises(ValueError, match=rf"^{name} ="):
        van_der_corput(**kwargs)


@pytest.mark.parametrize("kwargs", [dict(n=1.5), dict(n=1, k1=5.0), dict(n=1, k2=3.0),
                                    dict(n="1")])
def test_non_integer_arguments_raise_type_error(kwargs):
    # Non-integers are a type error (operator.index), as for range(); silently truncating 1.5
    # would pick a different sampling number.
    with pytest.raises(TypeError):
        van_der_corput(**kwargs)

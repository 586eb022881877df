"""Glimm's sampling numbers: the generalised van der Corput sequence (Toro 2001, section 7.3)."""
import math
import operator

from ._kernels import van_der_corput_kernel


def van_der_corput(n, k1=5, k2=3):
    """The n-th number (n >= 0) of the (k1, k2) van der Corput sequence, in [0, 1).

    The default (5, 3) gives 0.6, 0.2, 0.8, 0.4, 0.12 for n = 1..5. k1 must be an integer >= 2 and
    k2 an integer in [1, k1) coprime with k1, so every digit permutation is a bijection.
    """
    n = operator.index(n)
    k1 = operator.index(k1)
    k2 = operator.index(k2)
    if n < 0:
        raise ValueError(f"n = {n}: the sequence index must be >= 0")
    if n >= 2 ** 63:
        raise ValueError(f"n = {n}: the sequence index must be below 2**63 (a 64-bit integer)")
    if k1 < 2:
        raise ValueError(f"k1 = {k1}: the base must be an integer >= 2")
    if not 1 <= k2 < k1 or math.gcd(k1, k2) != 1:
        raise ValueError(f"k2 = {k2}: must lie in [1, {k1}) and be coprime with k1 = {k1}")
    return van_der_corput_kernel(n, k1, k2)



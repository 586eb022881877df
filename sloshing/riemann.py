"""Exact Riemann solver for the 1-D shallow-water equations (Toro 2001, ch. 5).

``star_state`` and ``sample`` are the checked Python entry points of the public interface
(README, "Using the solver"). The compiled versions, callable from other kernels, are
``star_state_kernel``, ``sample_kernel`` (which also carries a passive tangential velocity) and
``sample_star_kernel`` (sampling from a star state already computed) in ``sloshing._kernels``;
they are re-exported here.

Wave structure covered: two shocks, two rarefactions, shock-rarefaction either way (transcritical
fans included), dry bed left or right, and a dry middle (depth positivity violated).
"""
import numpy as np

from ._checks import finite, non_negative, positive
from ._kernels import (max_wave_speed_kernel, sample_kernel, sample_many_kernel,
                       sample_star_kernel, star_state_kernel)

__all__ = ["star_state", "sample", "star_state_kernel", "sample_kernel", "sample_star_kernel",
           "max_wave_speed_kernel"]


def _checked(hl, ul, hr, ur, g):
    return (non_negative("hl", hl, "m"), finite("ul", ul, "m/s"),
            non_negative("hr", hr, "m"), finite("ur", ur, "m/s"), positive("g", g, "m/s2"))


def star_state(hl, ul, hr, ur, g):
    """Exact depth and velocity (m, m/s) of the star region between the two waves.

    Raises ValueError on a negative or non-finite depth (naming the argument), a non-finite
    velocity or a non-positive gravity. Where the star region is dry (dry bed on one side, or a dry
    middle) the depth is 0 and the velocity is the wet/dry front speed (its mid-value for a dry
    middle; 0 when both sides are dry).
    """
    hl, ul, hr, ur, g = _checked(hl, ul, hr, ur, g)
    return star_state_kernel(hl, ul, hr, ur, g)


def sample(hl, ul, hr, ur, xi, g):
    """Exact self-similar solution (depth m, velocity m/s) at x/t = xi (m/s); dry states allowed.

    ``xi`` may be a scalar or an array; the result has its shape.
    """
    hl, ul, hr, ur, g = _checked(hl, ul, hr, ur, g)
    xi_array = np.asarray(xi, dtype=float)
    if not np.all(np.isfinite(xi_array)):
        raise ValueError("xi contains a non-finite value: x/t must be finite (m/s)")
    if xi_array.ndim == 0:
        h, u, _ = sample_kernel(hl, ul, 0.0, hr, ur, 0.0, float(xi_array), g)
        return h, u
    flat = xi_array.ravel()
    n = flat.size
    depth = np.empty(n)
    velocity = np.empty(n)
    sample_many_kernel(np.full(n, hl), np.full(n, ul), np.full(n, hr), np.full(n, ur), flat, g,
                       depth, velocity)
    return depth.reshape(xi_array.shape), velocity.reshape(xi_array.shape)

"""Cheap seeded noise for the UAV hot path (ROS-free).

``numpy.random.Generator.standard_normal()`` costs ~1-3 us per scalar call, too much at 200 Hz x 3
UAVs, so every noise consumer draws from a :class:`NormalPool`: a block of standard normals drawn
at once and handed out one Python float at a time (~0.1 us).  Each consumer gets its own child
generator (see :func:`child_generators`), so switching one noise source off does not change the
others' samples, and a seed gives identical runs.
"""
import math

import numpy as np


def child_generators(rng, names):
    """Independent child generators, one per name, all derived from ``rng`` in a fixed order.

    :param rng: ``numpy.random.Generator`` passed to the UAV (the only randomness source)
    :param names: iterable of consumer names (the order fixes the streams)
    :return: dict name -> ``numpy.random.Generator``
    """
    seeds = rng.integers(0, 2 ** 63 - 1, size=len(list(names)))
    return {n: np.random.Generator(np.random.PCG64(int(s))) for n, s in zip(names, seeds)}


class NormalPool:
    """Standard-normal samples as Python floats, drawn in blocks from one generator."""
    __slots__ = ('_gen', '_buf', '_i', '_n')

    def __init__(self, gen, block=2048):
        self._gen = gen
        self._n = int(block)
        self._buf = gen.standard_normal(self._n).tolist()
        self._i = 0

    def __call__(self):
        """One N(0, 1) sample [-]."""
        i = self._i
        if i >= self._n:
            self._buf = self._gen.standard_normal(self._n).tolist()
            i = 0
        self._i = i + 1
        return self._buf[i]


class GaussMarkov:
    """First-order Gauss-Markov (Ornstein-Uhlenbeck) process, exactly discretised.

    ``x_{k+1} = a x_k + sqrt(1 - a^2) sigma w_k`` with ``a = exp(-dt / tau)`` and ``w_k ~ N(0, 1)``:
    the stationary standard deviation is ``sigma`` and the autocorrelation at lag ``L`` is
    ``exp(-L / tau)`` whatever the step ``dt``.  The initial value is drawn from the stationary
    distribution (``x_0 ~ N(0, sigma^2)``).

    :param sigma: stationary standard deviation [unit of x]
    :param tau: correlation time [s] (> 0)
    :param normal: a :class:`NormalPool` (or any callable returning N(0, 1) floats)
    """
    __slots__ = ('sigma', 'tau', 'x', '_normal', '_dt', '_a', '_b')

    def __init__(self, sigma, tau, normal, x0=None):
        self.sigma = float(sigma)
        self.tau = float(tau)
        self._normal = normal
        self.x = self.sigma * normal() if x0 is None else float(x0)
        self._dt = -1.0
        self._a = 1.0
        self._b = 0.0

    def step(self, dt):
        """Advance by ``dt`` [s] and return the new value."""
        if dt != self._dt:
            self._dt = dt
            self._a = math.exp(-dt / self.tau)
            self._b = math.sqrt(max(0.0, 1.0 - self._a * self._a)) * self.sigma
        if self.sigma == 0.0:
            self.x = self._a * self.x
        else:
            self.x = self._a * self.x + self._b * self._normal()
        return self.x

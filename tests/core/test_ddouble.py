"""Double-double arithmetic (durer_core/ddouble.py) against exact Fractions."""

import math
from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from durer_core import ddouble as dd

floats = st.floats(min_value=-1e250, max_value=1e250, allow_nan=False, allow_infinity=False)
# products must stay finite and their errors normal: magnitudes 2**-400 to 2**400
moderate = st.one_of(st.just(0.0), st.floats(min_value=2.0 ** -400, max_value=2.0 ** 400).flatmap(
    lambda x: st.sampled_from([x, -x])))


def value(pair) -> F:
    return F(float(pair[0])) + F(float(pair[1]))


@pytest.mark.slow
@given(floats, floats)
def test_two_sum_is_exact(a, b):
    s, e = dd.two_sum(np.float64(a), np.float64(b))
    assert F(float(s)) + F(float(e)) == F(a) + F(b)
    assert s == np.float64(a) + np.float64(b)


@pytest.mark.slow
@given(moderate, moderate)
def test_two_prod_is_exact(a, b):
    p, e = dd.two_prod(np.float64(a), np.float64(b))
    assert F(float(p)) + F(float(e)) == F(a) * F(b)


@given(st.floats(min_value=-1.7e308, max_value=1.7e308))
def test_split_is_exact_up_to_the_largest_float(a):
    hi, lo = dd.split(np.array([a]))
    assert F(float(hi[0])) + F(float(lo[0])) == F(a)
    # each half has at most 27 significant bits, so products of halves are exact
    for h in (float(hi[0]), float(lo[0])):
        assert (math.frexp(h)[0] * 2 ** 27).is_integer()


def close(got: F, want: F, bits: int) -> bool:
    return abs(got - want) <= abs(want) * F(1, 2 ** bits)


@pytest.mark.slow
@given(moderate, moderate, moderate, moderate)
def test_add_sub_mul_div_carry_about_106_bits(a, b, c, d):
    x = dd.two_sum(np.float64(a), np.float64(b) * 2.0 ** -60)     # a real pair
    y = dd.two_sum(np.float64(c), np.float64(d) * 2.0 ** -60)
    X, Y = value(x), value(y)
    assert close(value(dd.add(x, y)), X + Y, 100) or abs(X + Y) < F(2) ** -800
    assert close(value(dd.sub(x, y)), X - Y, 100) or abs(X - Y) < F(2) ** -800
    assert close(value(dd.mul(x, y)), X * Y, 100) or abs(X * Y) < F(2) ** -700
    if Y != 0:
        assert close(value(dd.div(x, y)), X / Y, 100) or abs(X / Y) < F(2) ** -700


def test_cancellation_keeps_the_small_difference():
    """x - xmin z with the two terms equal to 50 bits: float64 keeps ~3 bits of the
    difference, double-double all of them."""
    z = np.array([2.5, 7.0, 0.37])
    xmin = np.float64(-0.05)
    x = xmin * z + np.array([1e-15, -3e-16, 2e-17])
    bz = dd.two_prod(xmin, z)
    got = dd.sub(dd.from_float(x), bz)
    for k in range(3):
        exact = F(float(x[k])) - F(float(xmin)) * F(float(z[k]))
        assert close(value((got[0][k], got[1][k])), exact, 100)

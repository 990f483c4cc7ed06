"""The compiled seeded draws (:mod:`vbictl.profiles._seeded_numba`) are numpy's, bit for bit.

The source of truth is numpy itself: ``np.random.default_rng(words).random(n)`` for a 1-D
``uint32`` array of entropy words (SeedSequence, then PCG64, then ``Generator.random``), compared
as the doubles' bit patterns.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("numba")

from vbictl.profiles import _seeded_numba as kernels  # noqa: E402

TOP = 2**32 - 1
DRAWS = 2070  # a realisation's uniform draws (1 in spacing, a 75 m road)


@pytest.fixture(scope="module", autouse=True)
def _compiled():
    kernels.uniform_draws(*kernels.dummy_args())


def numpys(words: np.ndarray, n: int) -> np.ndarray:
    """``default_rng(words).random(n)`` for one seed's ``uint32`` words."""
    assert words.dtype == np.uint32 and words.ndim == 1
    return np.random.default_rng(words).random(n)


def compiled(rows: list[np.ndarray], n: int, extra_rows: int = 3) -> np.ndarray:
    """:func:`uniform_draws` of seeds of one word count, in one call."""
    out = np.full((len(rows) + extra_rows, n), -1.0)
    kernels.uniform_draws(np.array(rows, np.uint32), out)
    np.testing.assert_array_equal(out[len(rows):], -1.0)  # rows past G are left as they were
    return out[:len(rows)]


def assert_same_bits(rows: list[np.ndarray], n: int) -> None:
    got = compiled(rows, n)
    want = np.array([numpys(r, n) for r in rows]).reshape(len(rows), n)
    np.testing.assert_array_equal(got.view(np.uint64), want.view(np.uint64))


@pytest.mark.parametrize("n", [0, 1, 2, 3, 5, DRAWS])
def test_three_word_seeds_give_numpys_draws(n):
    # the realisations' seeds: [seed, k, 2000], here with random seeds over all of uint32
    rng = np.random.default_rng(20240611)
    seeds = rng.integers(0, 2**32, 300, dtype=np.uint64)
    rows = [np.array([s, k, 2000], np.uint32) for k, s in enumerate(seeds)]
    assert_same_bits(rows, n)


@pytest.mark.parametrize("n_words", [1, 2, 3, 4, 5, 7])
@pytest.mark.parametrize("n", [0, 1, 2, 3, DRAWS])
def test_word_counts_below_at_and_above_the_pool_size(n_words, n):
    # SeedSequence's pool holds 4 words: fewer are padded by its hash, more are mixed in after
    rng = np.random.default_rng(n_words)
    rows = [rng.integers(0, 2**32, n_words, dtype=np.uint64).astype(np.uint32)
            for _ in range(20)]
    rows += [np.zeros(n_words, np.uint32), np.full(n_words, TOP, np.uint32),
             np.array([0, TOP] * n_words, np.uint32)[:n_words],
             np.array([TOP, 0] * n_words, np.uint32)[:n_words]]
    assert_same_bits(rows, n)


def test_the_kernel_is_ready_for_its_dummy_arguments():
    from vbictl import _jit
    from vbictl.profiles import _iso8608_numba

    args = kernels.dummy_args()
    _iso8608_numba.compile_spec()  # what vbictl warmup and the background compiler run
    assert _jit.ready(kernels.uniform_draws, _jit.signature(kernels.uniform_draws, args))
    words, out = args
    kernels.uniform_draws(words, out)
    np.testing.assert_array_equal(out[0], numpys(words[0], 1))

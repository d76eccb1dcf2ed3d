"""lptfoam.results.pdtable: the reused per-thread pandas parsers."""

import numpy as np
import pytest

from lptfoam.results import foamfile as ff
from lptfoam.results import pdtable

pd = ff._pandas()
pytestmark = pytest.mark.skipif(pd is None, reason="pandas is a test dependency")


@pytest.fixture(autouse=True)
def fresh_engines():
    pdtable._local.engines.clear()
    yield
    pdtable._local.engines.clear()


def test_reused_parser_is_probed_and_used():
    assert pdtable._reuse(pd) is True  # pandas 3.1 (the test dependency) has load_buffer
    got = pdtable.table(pd, b"\n(1 2 3)\n(4 5 6)", 3, np.float64)
    assert got.tolist() == [[1, 2, 3], [4, 5, 6]]
    assert ("vector", 3, "<f8") in pdtable._local.engines


@pytest.mark.parametrize(
    ("bad", "ncomp", "dtype"),
    [
        (b"\n1\n  2\n3", 1, np.float64),  # tokenizer error after a good row
        (b"\n1\nnan\n3", 1, np.int64),  # conversion error
        (b"\n(4  5 6)\n(7 8 9)", 3, np.float64),  # doubled space: an extra field
    ],
)
def test_failed_piece_leaves_nothing_behind(bad, ncomp, dtype):
    with pytest.raises(pdtable.ParseFailed):
        pdtable.table(pd, bad, ncomp, dtype)
    good = b"\n10\n20" if ncomp == 1 else b"\n(10 20 30)\n(40 50 60)"
    got = pdtable.table(pd, good, ncomp, dtype)
    want = [[10], [20]] if ncomp == 1 else [[10, 20, 30], [40, 50, 60]]
    assert got.tolist() == want  # exactly the good rows: no leftovers of the failed parse
    assert len(pdtable._local.engines) == 1  # and the fast path is still in use


def test_records_after_a_failed_piece():
    with pytest.raises(pdtable.ParseFailed):
        pdtable.records(pd, b"\n(1 2 3) 4.5\n(5 6 7) 8", 3, 1)  # non-integer label
    scal, lab = pdtable.records(pd, b"\n(1 2 3) 4\n(5 6 7) 8", 3, 1)
    assert scal.tolist() == [[1, 2, 3], [5, 6, 7]] and lab.tolist() == [[4], [8]]


def test_row_count_guard():
    # a blank line inside a piece: pandas skips it, the line count does not match -> refused
    # (the careful path reads it)
    with pytest.raises(pdtable.ParseFailed):
        pdtable.table(pd, b"\n1\n\n2", 1, np.float64)

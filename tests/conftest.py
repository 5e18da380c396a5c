"""Fixtures shared by the checker tests of several notebooks."""

import pytest

from priorlab.exercises.predictions import BOOK


@pytest.fixture
def fresh_book():
    """No prediction recorded and no experiment run, before and after the test (a new kernel)."""
    BOOK.recorded.clear()
    BOOK.ran.clear()
    yield
    BOOK.recorded.clear()
    BOOK.ran.clear()

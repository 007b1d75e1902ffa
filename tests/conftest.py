import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # for tests/independent.py

import musclelab as ml  # noqa: E402


@pytest.fixture(scope="session")
def p():
    return ml.soleus()

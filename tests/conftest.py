import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # for tests/independent.py

import musclelab as ml  # noqa: E402


def pytest_collection_modifyitems(config, items):
    """Browser tests last: the quick unit tests report first."""
    items.sort(key=lambda item: "tests/browser/" in item.nodeid.replace("\\", "/"))


@pytest.fixture(scope="session")
def p():
    return ml.soleus()

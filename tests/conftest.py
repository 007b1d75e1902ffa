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


@pytest.fixture
def sent(monkeypatch):
    """Every widget message from now on (the UI tests): (widget, message, buffers)."""
    import ipywidgets as widgets  # here: the core's tests never import widget libraries

    messages = []
    send = widgets.Widget._send

    def record(self, msg, buffers=None):
        messages.append((self, msg, buffers))
        return send(self, msg, buffers)

    monkeypatch.setattr(widgets.Widget, "_send", record)
    return messages

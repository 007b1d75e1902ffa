import os
import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # for tests/independent.py
sys.path.insert(0, str(Path(__file__).parent / "browser"))  # browser_harness, for the Binder server

import binder_env  # noqa: E402
import browser_harness  # noqa: E402

import musclelab as ml  # noqa: E402


def pytest_collection_modifyitems(config, items):
    """Browser tests last, the Binder and wheel tests (each a venv install) after them: the
    quick unit tests report first."""
    def venv_install(item) -> bool:
        return any(item.get_closest_marker(name) for name in ("binder", "wheel"))

    items.sort(key=lambda item: (venv_install(item),
                                 "tests/browser/" in item.nodeid.replace("\\", "/")))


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


def _hypothesis_profiles():
    """``make test`` runs a short profile; HYPOTHESIS_PROFILE=deep a thousand settings per
    property (no deadline: a tight reference solve takes tens of milliseconds)."""
    import os

    from hypothesis import HealthCheck, settings

    common = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                        HealthCheck.filter_too_much])
    settings.register_profile("default", max_examples=200, **common)
    settings.register_profile("deep", max_examples=1000, **common)
    settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


_hypothesis_profiles()


# --- the offline HTML site (musclelab/site): one export per session ---------------------------


@pytest.fixture(scope="session")
def exported_site(tmp_path_factory):
    """The whole site exported once (every notebook executed), for the site's tests and its
    browser tests. Without the npm packages it skips, or fails when CI is set."""
    import os

    from site_pages import NODE_MODULES, REPO, site_model_source

    from musclelab.site.build import export_site

    if not NODE_MODULES.is_dir():
        reason = (f"{NODE_MODULES} is missing: `make test` installs web/package.json there "
                  f"(npm ci)")
        if "CI" in os.environ:
            pytest.fail(f"{reason}; CI is set, so the site's tests must run", pytrace=False)
        pytest.skip(reason)
    out = tmp_path_factory.mktemp("export") / "site"
    return export_site(out, notebooks=REPO / "notebooks", model=site_model_source(),
                       node_modules=NODE_MODULES)


# --------------------------------------------------------------------------------------------
# The Binder environment (tests/binder_env.py): built once, on first use, removed at the end
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="session")
def binder_repo(tmp_path_factory):
    """A copy of the files git would commit: what Binder gets from the code host."""
    return binder_env.copy_repository(tmp_path_factory.mktemp("binder") / "repo")


@pytest.fixture(scope="session")
def binder_venv(binder_repo):
    """A fresh venv with binder/requirements.txt installed from ``binder_repo``, as Binder's
    builder installs it (needs PyPI). Without the Python that binder/runtime.txt names: a
    failure in CI, a skip outside."""
    version = binder_env.runtime_version()
    python = binder_env.interpreter(version)
    if python is None:
        reason = f"no Python {version} (binder/runtime.txt) to build the Binder environment"
        if "CI" in os.environ:
            pytest.fail(reason, pytrace=False)
        pytest.skip(reason)
    venv = binder_repo.parent / "venv"
    try:
        yield binder_env.build(binder_repo, venv, python, log_path=binder_env.PIP_LOG)
    finally:
        shutil.rmtree(venv, ignore_errors=True)  # ~500 MB


@pytest.fixture(scope="session")
def binder_server_url(binder_venv, tmp_path_factory):
    """``jupyter lab`` of the Binder venv, rooted at the repository copy as on Binder (with
    Voila's server extension, which the voila package enables): its base URL."""
    env = browser_harness.isolated_jupyter_env(tmp_path_factory.mktemp("binder-jupyter"))
    with browser_harness.jupyterlab_server(
        binder_venv.root, env=env, log_path=browser_harness.ARTIFACTS / "binder-server.log",
        checkpoint_dir=tmp_path_factory.mktemp("binder-checkpoints"), python=binder_venv.python,
    ) as url:
        yield url

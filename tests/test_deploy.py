"""deploy/jupyterhub_config.py as JupyterHub loads it, for each recipe and the defaults a course
gets (a real hub runs it in tests/browser/test_jupyterhub.py, with MUSCLELAB_HUB_RECIPE=both)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from traitlets.config.loader import PyFileConfigLoader

DEPLOY = Path(__file__).resolve().parents[1] / "deploy"


def load(monkeypatch, **env):
    for name in [n for n in os.environ if n.startswith("MUSCLELAB_")]:
        monkeypatch.delenv(name)
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    return PyFileConfigLoader("jupyterhub_config.py", path=str(DEPLOY)).load_config()


def test_the_default_is_the_service_for_the_machine_s_accounts(monkeypatch):
    c = load(monkeypatch)
    (service,) = c.JupyterHub.services
    assert service["name"] == "musclelab" and service["url"] == "http://127.0.0.1:8866"
    command = service["command"]
    assert command[:2] == ["musclelab", "serve"]
    assert command[command.index("--base-url") + 1] == "/services/musclelab/"
    assert command[command.index("--trusted-proxy") + 1] == "127.0.0.1"
    assert command[command.index("--class-size") + 1] == "30"
    assert c.JupyterHub.default_url == "/services/musclelab/"
    assert c.JupyterHub.authenticator_class == "pam"
    assert "spawner_class" not in c.JupyterHub and "default_url" not in c.Spawner
    assert {"name": "user", "scopes": ["self", "access:services!service=musclelab"]} in (
        c.JupyterHub.load_roles)


def test_per_user_servers_open_the_app_with_its_template(monkeypatch):
    c = load(monkeypatch, MUSCLELAB_HUB_RECIPE="per-user", MUSCLELAB_APP="/course/app.ipynb",
             MUSCLELAB_HUB_SPAWNER="kubespawner.KubeSpawner")
    assert "services" not in c.JupyterHub and "default_url" not in c.JupyterHub
    assert c.Spawner.default_url == "/voila/render/course/app.ipynb"
    assert c.JupyterHub.spawner_class == "kubespawner.KubeSpawner"
    assert "--VoilaConfiguration.template=musclelab" in c.Spawner.args
    assert "--allow-root" not in c.Spawner.args  # only the tests' "simple" spawner as root


def test_the_site_values_come_from_the_environment(monkeypatch):
    c = load(monkeypatch, MUSCLELAB_HUB_RECIPE="both", MUSCLELAB_SERVICE_PORT="9000",
             MUSCLELAB_COMMAND="/srv/ml/bin/python -m musclelab", MUSCLELAB_CLASS_SIZE="60",
             MUSCLELAB_HUB_ALLOWED_USERS="ada, bob,", MUSCLELAB_SERVICE_USER="musclelab",
             MUSCLELAB_PROXY_COMMAND="/srv/hub/node_modules/.bin/configurable-http-proxy")
    (service,) = c.JupyterHub.services
    assert service["url"] == "http://127.0.0.1:9000" and service["user"] == "musclelab"
    assert service["command"][:5] == ["/srv/ml/bin/python", "-m", "musclelab", "serve", "--ip"]
    assert service["command"][service["command"].index("--class-size") + 1] == "60"
    assert c.Authenticator.allowed_users == {"ada", "bob"}
    assert c.ConfigurableHTTPProxy.command == [
        "/srv/hub/node_modules/.bin/configurable-http-proxy"]
    assert c.Spawner.default_url == "/voila/render/notebooks/app.ipynb"
    assert "default_url" not in c.JupyterHub  # both: after the login, the own server


def test_an_unknown_recipe_is_named(monkeypatch):
    with pytest.raises(ValueError, match="MUSCLELAB_HUB_RECIPE must be one of service, "
                                         "per-user, both, got 'per_user'"):
        load(monkeypatch, MUSCLELAB_HUB_RECIPE="per_user")


def test_the_proxy_is_pinned():
    package = json.loads((DEPLOY / "package.json").read_text())
    lock = json.loads((DEPLOY / "package-lock.json").read_text())
    (version,) = package["dependencies"].values()
    assert lock["packages"]["node_modules/configurable-http-proxy"]["version"] == version

# JupyterHub configuration for musclelab: the two recipes of docs/classroom.md, used as they are
# by tests/browser/test_jupyterhub.py. Start the hub with
#
#     jupyterhub -f deploy/jupyterhub_config.py
#
# from the folder where the hub keeps its state (jupyterhub.sqlite, the cookie secret, the
# proxy's pid file). The site-specific values come from environment variables, with defaults:
#
#   MUSCLELAB_HUB_RECIPE   "service" (default): the app as a hub service, one class server
#                          (`musclelab serve`) that the hub starts and proxies at
#                          /services/musclelab/, for every student;
#                          "per-user": each student's own Jupyter server (the spawner's), which
#                          opens the app (Voila) at once; "both": the two at once.
#   MUSCLELAB_HUB_URL      where students reach the hub (default http://:8000, every interface;
#                          put TLS in front of it, or set c.JupyterHub.ssl_cert/ssl_key).
#   MUSCLELAB_HUB_API_URL  the hub's own API, for the proxy, the service and the servers
#                          (default http://127.0.0.1:8081).
#   MUSCLELAB_PROXY_API_URL  configurable-http-proxy's API (default http://127.0.0.1:8001).
#   MUSCLELAB_PROXY_COMMAND  the proxy's executable (default configurable-http-proxy, from PATH;
#                          `npm ci` in a copy of deploy/ installs the pinned version in
#                          node_modules/.bin/).
#   MUSCLELAB_HUB_AUTHENTICATOR  how students log in (default "pam": the machine's accounts);
#                          any JupyterHub authenticator's name or class, e.g.
#                          "oauthenticator.GenericOAuthenticator". "dummy" accepts any name and
#                          password: for tests only.
#   MUSCLELAB_HUB_ALLOWED_USERS  user names allowed to log in, comma-separated (default: none
#                          listed; JupyterHub then lets in nobody unless the authenticator
#                          allows everyone, as "dummy" does).
#
# The service recipe:
#   MUSCLELAB_COMMAND      the musclelab executable of the environment the class server runs in
#                          (default musclelab, from PATH), e.g. /srv/musclelab/.venv/bin/musclelab.
#   MUSCLELAB_SERVICE_PORT the class server's port on this machine (default 8866).
#   MUSCLELAB_CLASS_SIZE   ready kernels kept for the class (default 30; see musclelab serve).
#   MUSCLELAB_SERVICE_USER the system account the class server runs as (default: the hub's own);
#                          a hub that runs as root should name an unprivileged one.
# The class server gives the app to users logged in to the hub only (every user of the hub may;
# a narrower c.JupyterHub.load_roles below limits it to some).
#
# The per-user recipe:
#   MUSCLELAB_HUB_SPAWNER  how students' servers start (default "localprocess": one process per
#                          student, as that student's system account); e.g.
#                          "kubespawner.KubeSpawner" spreads them over a cluster. "simple" runs
#                          every server as the hub's own account: for tests only.
#   MUSCLELAB_SINGLEUSER   the command of a student's server (default jupyterhub-singleuser, from
#                          PATH); its environment needs musclelab[app] and jupyterhub.
#   MUSCLELAB_NOTEBOOK_DIR the folder a student's server shows (default: the student's home);
#   MUSCLELAB_APP          the app's notebook in that folder (default notebooks/app.ipynb): the
#                          page a student's server opens at first.
#   MUSCLELAB_JUPYTER_PATH a folder put on the JUPYTER_PATH of the users' servers (default
#                          none); an install from a checkout (pip install -e) needs
#                          <checkout>/musclelab/classroom/jupyter-data there, for the app's
#                          Voila template ("musclelab", without requests to a CDN); a regular
#                          install has it in share/jupyter.
#
# `c` is JupyterHub's configuration object; get_config() is defined while the hub loads this.

import os
import shlex

c = get_config()  # noqa: F821


def setting(name, default=""):
    """The environment variable ``name``, or ``default`` where it is unset or empty."""
    return os.environ.get(name, "").strip() or default


RECIPES = ("service", "per-user", "both")
recipe = setting("MUSCLELAB_HUB_RECIPE", "service")
if recipe not in RECIPES:
    raise ValueError(f"MUSCLELAB_HUB_RECIPE must be one of {', '.join(RECIPES)}, got {recipe!r}")

# --- the hub, its proxy and the login ------------------------------------------------------

c.JupyterHub.bind_url = setting("MUSCLELAB_HUB_URL", "http://:8000")
c.JupyterHub.hub_bind_url = setting("MUSCLELAB_HUB_API_URL", "http://127.0.0.1:8081")
c.ConfigurableHTTPProxy.api_url = setting("MUSCLELAB_PROXY_API_URL", "http://127.0.0.1:8001")
c.ConfigurableHTTPProxy.command = shlex.split(
    setting("MUSCLELAB_PROXY_COMMAND", "configurable-http-proxy"))
c.JupyterHub.authenticator_class = setting("MUSCLELAB_HUB_AUTHENTICATOR", "pam")
allowed = [name.strip() for name in setting("MUSCLELAB_HUB_ALLOWED_USERS").split(",")]
if any(allowed):
    c.Authenticator.allowed_users = {name for name in allowed if name}

# --- recipe 1: the app as a hub service ----------------------------------------------------

if recipe in ("service", "both"):
    port = setting("MUSCLELAB_SERVICE_PORT", "8866")
    service = {
        "name": "musclelab",
        "url": f"http://127.0.0.1:{port}",
        "command": [
            *shlex.split(setting("MUSCLELAB_COMMAND", "musclelab")), "serve",
            "--ip", "127.0.0.1", "--port", port,
            "--class-size", setting("MUSCLELAB_CLASS_SIZE", "30"),
            # the proxy keeps the path: the class server answers under it
            "--base-url", "/services/musclelab/",
            # every page comes through the proxy, on this machine: count each for the
            # student's address, which the proxy names in X-Forwarded-For
            "--trusted-proxy", "127.0.0.1",
        ],
        # the class server's Jupyter dirs: the hub's, where they are set
        "environment": {name: os.environ[name] for name in (
            "JUPYTER_CONFIG_DIR", "JUPYTER_DATA_DIR", "JUPYTER_RUNTIME_DIR", "IPYTHONDIR",
            "JUPYTER_PATH") if name in os.environ},
    }
    if setting("MUSCLELAB_SERVICE_USER"):
        service["user"] = setting("MUSCLELAB_SERVICE_USER")
    # the class server lets in the hub's logged-in users only (it finds out by OAuth with the
    # hub); the hub does not ask them to authorize it, it is the course's own
    service["oauth_no_confirm"] = True
    c.JupyterHub.services = [service]
    # every user may use it (JupyterHub's "user" role, plus access to the service)
    c.JupyterHub.load_roles = [{
        "name": "user", "scopes": ["self", "access:services!service=musclelab"]}]
    if recipe == "service":
        # after the login, the app rather than the hub's home page
        c.JupyterHub.default_url = "/services/musclelab/"

# --- recipe 2: per-user servers that open the app ------------------------------------------

if recipe in ("per-user", "both"):
    spawner = setting("MUSCLELAB_HUB_SPAWNER", "localprocess")
    c.JupyterHub.spawner_class = spawner
    c.Spawner.cmd = shlex.split(setting("MUSCLELAB_SINGLEUSER", "jupyterhub-singleuser"))
    if setting("MUSCLELAB_NOTEBOOK_DIR"):
        c.Spawner.notebook_dir = setting("MUSCLELAB_NOTEBOOK_DIR")
    # the page a student's server opens: the app in Voila (its server extension comes with
    # musclelab[app]), with the app's template
    app = setting("MUSCLELAB_APP", "notebooks/app.ipynb").lstrip("/")
    c.Spawner.default_url = f"/voila/render/{app}"
    c.Spawner.args = [
        "--VoilaConfiguration.template=musclelab",
        # no MathJax from cdnjs.cloudflare.com (Voila's default as a server extension unless
        # both are None): the page loads nothing from outside the hub, as the class server's
        '--ServerApp.tornado_settings={"mathjax_url": None, "mathjax_config": None}',
    ]
    if setting("MUSCLELAB_JUPYTER_PATH"):
        c.Spawner.environment = {"JUPYTER_PATH": setting("MUSCLELAB_JUPYTER_PATH")}
    if spawner == "simple" and os.geteuid() == 0:
        # every server runs as the hub's account: root, in a CI container
        c.Spawner.args.append("--allow-root")
    # each student's kernel lives in their own server: its limits are the spawner's, e.g.
    # c.Spawner.mem_limit = "1G" (KubeSpawner and systemdspawner enforce it)

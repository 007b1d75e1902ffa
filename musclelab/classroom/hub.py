"""The class server as a JupyterHub service: only the hub's logged-in users get the app.

JupyterHub starts a service with its name, its API token and its OAuth client in the
environment (JUPYTERHUB_SERVICE_NAME, JUPYTERHUB_API_TOKEN, JUPYTERHUB_CLIENT_ID, ...). A page
request without the service's login cookie is sent to the hub's login (OAuth: the hub asks for
the student's login if it does not know them yet, and sends them back to the service's
``oauth_callback`` with a code the service exchanges for their token); one with it gets the
app if the user may access the service (the ``access:services!service=NAME`` scope). Such a
redirect costs no kernel: the hub's own checks that the service is up (a GET of the page,
without a cookie, at the hub's start and every minute) are answered that way too.
The kernel's websocket asks for no login of its own: its address holds the kernel's id, which
only the page of a logged-in user gets (the status page, counts only, needs none either).

jupyterhub is imported only here, and only for a hub service (``musclelab[hub]``).
"""

from __future__ import annotations

import os
from urllib.parse import urlparse

#: Set by JupyterHub in the environment of every service it starts.
SERVICE_NAME = "JUPYTERHUB_SERVICE_NAME"


def is_hub_service(environ=None) -> bool:
    """Whether this process is a JupyterHub service (the hub named it in the environment).

    Parameters
    ----------
    environ : mapping, optional
        The environment to look in (default: this process's).

    Returns
    -------
    bool
        True when JUPYTERHUB_SERVICE_NAME is set and not empty.
    """
    environ = os.environ if environ is None else environ
    return bool(environ.get(SERVICE_NAME))


def check_installed() -> None:
    """ValueError in words when jupyterhub, which a hub service needs, is not installed.

    Raises
    ------
    ValueError
        If the jupyterhub package cannot be imported here.
    """
    import importlib.util

    if importlib.util.find_spec("jupyterhub") is None:
        raise ValueError(
            f"musclelab serve as a JupyterHub service ({SERVICE_NAME} is set) needs the "
            "jupyterhub package in its environment: pip install 'musclelab[hub]'")


def hub_oauth():
    """The service's OAuth client of the hub, configured from the environment.

    Returns
    -------
    jupyterhub.services.auth.HubOAuth
        The process's one instance (also the one the OAuth callback handler uses).

    Raises
    ------
    RuntimeError
        If jupyterhub is not installed in the class server's environment.
    """
    try:
        from jupyterhub.services.auth import HubOAuth
    except ImportError:
        raise RuntimeError(
            "musclelab serve as a JupyterHub service needs the jupyterhub package in its "
            "environment: pip install 'musclelab[hub]'") from None
    return HubOAuth.instance()


def callback_route(auth) -> tuple[str, type]:
    """The tornado route of the service's OAuth callback: its path and handler.

    Parameters
    ----------
    auth : jupyterhub.services.auth.HubOAuth
        The service's OAuth client (``hub_oauth``).

    Returns
    -------
    tuple of (str, type)
        The path the hub sends a logged-in student back to, and JupyterHub's handler for it.
    """
    from jupyterhub.services.auth import HubOAuthCallbackHandler

    return urlparse(auth.oauth_redirect_uri).path, HubOAuthCallbackHandler


def login_url(auth, handler) -> str:
    """Where a page request without a login goes: the hub's OAuth authorization, which comes
    back to the page (``handler.request.uri``) once the student is logged in.

    Parameters
    ----------
    auth : jupyterhub.services.auth.HubOAuth
        The service's OAuth client (``hub_oauth``).
    handler : tornado.web.RequestHandler
        The page request; it gets the OAuth state cookie.

    Returns
    -------
    str
        The URL to redirect to.
    """
    from tornado.httputil import url_concat

    params, verifier = {}, None
    if getattr(auth, "pkce_enabled", False):  # JupyterHub 6
        verifier, challenge, method = auth.generate_pkce_code_challenge()
        params.update(code_challenge=challenge, code_challenge_method=method)
    if verifier is None:
        state = auth.set_state_cookie(handler, next_url=handler.request.uri)
    else:
        state = auth.set_state_cookie(handler, next_url=handler.request.uri,
                                      code_verifier=verifier)
    params["state"] = state
    return url_concat(auth.login_url, params)


async def logged_in_user(auth, handler) -> dict | None:
    """The hub user of a page request, if logged in and allowed to use the service.

    Parameters
    ----------
    auth : jupyterhub.services.auth.HubOAuth
        The service's OAuth client (``hub_oauth``).
    handler : tornado.web.RequestHandler
        The page request.

    Returns
    -------
    dict or None
        The hub's model of the user; None without a login.

    Raises
    ------
    tornado.web.HTTPError
        403 for a logged-in user without access to the service.
    """
    import tornado.web

    user = await auth.get_user(handler, sync=False)
    if not user:
        return None
    if not auth.check_scopes(auth.access_scopes, user):
        raise tornado.web.HTTPError(
            403, reason=f"{user.get('name', 'This user')} may not use the app: ask the "
                        "course's staff for access")
    return user

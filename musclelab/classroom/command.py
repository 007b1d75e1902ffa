"""``musclelab serve``: the app for a class (the server is imported only when it runs)."""

from __future__ import annotations

import argparse
import errno
import ipaddress
import re
import socket
from pathlib import Path

from .. import resources
from ..validation import parse_number
from .hub import check_installed, is_hub_service

#: A whole number as people type it (ASCII digits, an optional sign).
WHOLE = re.compile(r"[+-]?[0-9]+")

DEFAULT_NOTEBOOK = resources.app_notebook()
DEFAULT_PORT = 8866
DEFAULT_IP = "127.0.0.1"
DEFAULT_CLASS_SIZE = 30
MAX_CLASS_SIZE = 500
DEFAULT_GRACE_S = 30.0
DEFAULT_TIMEOUT_S = 60.0
DEFAULT_PAGES_PER_ADDRESS = 4
DEFAULT_KERNEL_MEMORY_MB = 512
MIN_KERNEL_MEMORY_MB, MAX_KERNEL_MEMORY_MB = 256, 65536

DESCRIPTION = (
    "Serve the app (notebooks/app.ipynb) to a class with Voila: CLASS_SIZE kernels that have "
    "already run the app are started ahead, one at a time; each page gets one; more are "
    "started while the class works, paced so that the students' kernels keep the processors "
    "they need; the kernel of a page that was closed is shut down after the grace period. "
    "Pages show no code and no tracebacks, load nothing from the internet, and can run no "
    "code in their kernel (only widget messages pass). Each ready kernel takes about 155 MB, "
    "about 210 MB once every lab has been used; at most 2 x CLASS_SIZE kernels run at once, "
    "and one address holds at most --max-pages-per-address of them.")
EPILOG = (
    "The pool's counts: http://IP:PORT/BASE_URL/musclelab/status (JSON). Stop with Ctrl-C.\n\n"
    "Started by JupyterHub as a service (deploy/jupyterhub_config.py), the app is for the "
    "hub's logged-in users only: a page without the login goes to the hub's first.\n\n"
    "Examples:\n"
    "  musclelab serve                                  # this machine only, port 8866\n"
    "  musclelab serve --ip 0.0.0.0 --class-size 30     # on every network interface (a "
    "class network)\n"
    "  musclelab serve --base-url /services/musclelab/ --trusted-proxy 127.0.0.1"
    "   # a JupyterHub service")


def _whole(name: str, low: int, high: int, unit: str = ""):
    unit = f" {unit}" if unit else ""

    def parse(text: str) -> int:
        if not WHOLE.fullmatch(text.strip()):  # not "1_0", nor digits of other scripts
            raise argparse.ArgumentTypeError(
                f"{name} must be a whole number from {low} to {high}{unit}, got {text!r}")
        value = int(text)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(
                f"{name} must be from {low} to {high}{unit}, got {value}")
        return value

    parse.__name__ = name
    return parse


def _seconds(name: str, low: float, high: float):
    def parse(text: str) -> float:
        value = parse_number(text)
        if value is None:  # also "1_0", digits of other scripts, inf and nan
            raise argparse.ArgumentTypeError(
                f"{name} must be a number of seconds from {low:g} to {high:g}, got {text!r}")
        if not low <= value <= high:  # also rejects nan
            raise argparse.ArgumentTypeError(
                f"{name} must be from {low:g} to {high:g} s, got {value:g}")
        return value

    parse.__name__ = name
    return parse


def _address(text: str) -> str:
    if text == "localhost":
        return text
    try:
        return str(ipaddress.ip_address(text))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"address must be an IP address such as 127.0.0.1 (this machine only) or 0.0.0.0 "
            f"(every network interface), got {text!r}") from None


def _network(text: str) -> str:
    try:
        return str(ipaddress.ip_network(text, strict=False))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"trusted proxy must be an IP address or network such as 127.0.0.1 or "
            f"10.0.0.0/8, got {text!r}") from None


def _base_url(text: str) -> str:
    if not re.fullmatch(r"/([A-Za-z0-9._~-]+/)*", text if text.endswith("/") else text + "/"):
        raise argparse.ArgumentTypeError(
            f"base URL must be a path such as / or /services/musclelab/, got {text!r}")
    return text if text.endswith("/") else text + "/"


def add_command(subparsers, formatter_class=argparse.HelpFormatter) -> argparse.ArgumentParser:
    """Add ``serve`` to the ``musclelab`` command's sub-parsers."""
    p = subparsers.add_parser(
        "serve", help="serve the app to a class (Voila, kernels started ahead)",
        description=DESCRIPTION, epilog=EPILOG, allow_abbrev=False,
        formatter_class=formatter_class)
    p.add_argument("--port", type=_whole("port", 1, 65535), default=DEFAULT_PORT,
                   help=f"TCP port (default {DEFAULT_PORT})")
    p.add_argument("--ip", type=_address, default=DEFAULT_IP,
                   help=f"address to listen on (default {DEFAULT_IP}: this machine only; "
                        "0.0.0.0: every network interface, for a class network)")
    p.add_argument("--base-url", type=_base_url, default="/", metavar="PATH",
                   help="the path the app is served under (default /; behind JupyterHub as "
                        "the service NAME: /services/NAME/)")
    p.add_argument("--class-size", type=_whole("class size", 1, MAX_CLASS_SIZE),
                   default=DEFAULT_CLASS_SIZE, metavar="N",
                   help=f"ready kernels kept for arriving students (default "
                        f"{DEFAULT_CLASS_SIZE}; at most twice as many run while a class "
                        "works)")
    p.add_argument("--grace", type=_seconds("grace period", 0, 86400), default=DEFAULT_GRACE_S,
                   metavar="SECONDS",
                   help=f"how long a closed page's kernel is kept (default "
                        f"{DEFAULT_GRACE_S:g} s): a page whose network dropped out reconnects "
                        "to it within that; a reloaded page gets a new kernel, and the old one "
                        "counts for its address until then")
    p.add_argument("--timeout", type=_seconds("cell timeout", 1, 3600),
                   default=DEFAULT_TIMEOUT_S, metavar="SECONDS",
                   help=f"longest a cell of the app may run while a kernel is prepared "
                        f"(default {DEFAULT_TIMEOUT_S:g} s)")
    p.add_argument("--max-pages-per-address", type=_whole("pages per address", 0, MAX_CLASS_SIZE),
                   default=DEFAULT_PAGES_PER_ADDRESS, metavar="N",
                   help=f"pages of the app one address may have at once (default "
                        f"{DEFAULT_PAGES_PER_ADDRESS}; a closed page counts until its kernel is "
                        "shut down, a page waiting for a kernel counts too); a further page is "
                        "refused with HTTP 429 and a sentence saying why. 0: no limit (for a "
                        "class that reaches the server through one address, e.g. a NAT, with "
                        "no proxy to name each student)")
    p.add_argument("--trusted-proxy", type=_network, action="append", default=[],
                   metavar="ADDRESS",
                   help="a proxy in front of the server (repeatable; an address or a network "
                        "such as 10.0.0.0/8), e.g. JupyterHub's configurable-http-proxy: for "
                        "a request from it, the page counts for the address the proxy names "
                        "in X-Forwarded-For, not for the proxy. Without it every page that "
                        "comes through a proxy counts for the proxy's one address. Only list "
                        "proxies: anyone else could write any address there")
    p.add_argument("--kernel-memory", type=_whole("kernel memory", MIN_KERNEL_MEMORY_MB,
                                                  MAX_KERNEL_MEMORY_MB, "MB"),
                   default=DEFAULT_KERNEL_MEMORY_MB, metavar="MB",
                   help=f"memory one page's kernel may use (default "
                        f"{DEFAULT_KERNEL_MEMORY_MB} MB; the app needs about 210 MB): a kernel "
                        "that uses more is stopped, its page says so and the server starts "
                        "another")
    p.add_argument("--notebook", type=Path, default=DEFAULT_NOTEBOOK, metavar="PATH",
                   help="the notebook to serve (default: the app, notebooks/app.ipynb as "
                        "installed with musclelab)")
    p.set_defaults(handler=run_serve)
    return p


def check_port_free(ip: str, port: int) -> None:
    """ValueError naming --port when another program listens on ``ip``:``port``."""
    family = socket.AF_INET6 if ":" in ip else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as sock:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            sock.bind((ip, port))
        except OSError as err:
            if err.errno == errno.EADDRINUSE:
                raise ValueError(f"--port: {port} is already in use on {ip} (another server?); "
                                 "choose another with --port") from None
            raise ValueError(f"--ip/--port: cannot listen on {ip}:{port}: "
                             f"{err.strerror or err}") from None


def run_serve(args) -> int:
    notebook = args.notebook.resolve()
    if not notebook.is_file():
        raise ValueError(f"--notebook: no such notebook: {args.notebook}")
    if notebook.suffix != ".ipynb":
        raise ValueError(f"--notebook: Voila serves .ipynb notebooks, got {args.notebook}")
    check_port_free(args.ip, args.port)
    hub_service = is_hub_service()
    if hub_service:
        check_installed()
    from .server import serve, voila_argv  # Voila and the widget stack: only now

    host = args.ip
    if host in ("0.0.0.0", "::"):
        host = "<this machine's address>"  # every interface: students use the network address
    url = f"http://{host}:{args.port}{args.base_url}"
    print(f"musclelab: serving {notebook.name} for a class of {args.class_size} at {url} ; "
          f"the kernels start one at a time (about 2 s each), see {url}musclelab/status",
          flush=True)
    serve(voila_argv(notebook, port=args.port, ip=args.ip, base_url=args.base_url,
                     class_size=args.class_size, grace_s=args.grace, timeout_s=args.timeout,
                     max_per_address=args.max_pages_per_address,
                     kernel_memory_mb=args.kernel_memory,
                     trusted_proxies=args.trusted_proxy,
                     jupyterhub_service=hub_service))
    return 0

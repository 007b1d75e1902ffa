"""The class server: Voila 0.5.13 with the class pool (``kernels.ClassroomKernelManager``).

What it changes in Voila, and why:

* the kernel manager: Voila's pool and idle culler cannot hold a class (see ``kernels``);
* the page handler: every page goes through the pool. Voila's own handler starts a kernel of
  its own, unpaced, whenever the pool looks empty, before the first kernel is ready, and for
  any ``?template=`` or ``?theme=`` in the URL; here a page waits for the next ready kernel
  instead, and gets a 503 answer ("come back in a minute") after ``handout_timeout``. Each
  page is counted for the address it came from (``client_address``: behind a proxy listed in
  ``trusted_proxies``, the address the proxy names in X-Forwarded-For): an address that holds
  ``max_per_address`` kernels already gets a 429 answer in words at once. A page whose client
  went away while it waited stops waiting;
* the websocket, from the page: only what the app's widget front ends send (ipywidgets 8,
  bqplot and anywidget, checked in tests/browser/test_class_server.py): ``WIDGET_MESSAGES`` on
  the shell channel, and ``comm_open`` only for ipywidgets' control comm (``PAGE_COMM_TARGETS``,
  which a page opens once to ask for every widget's state), at most ``MAX_COMM_OPENS`` times
  per connection. A ``comm_open`` for any other target would make the kernel build a widget of
  the page's choosing, as many as it likes. A frame is checked before jupyter_server reads it:
  its reader takes a frame's first bytes for a count of parts and builds a list that long
  (some 10^17 for 8 bytes of 0xff, and the server never comes back). At most
  ``MAX_SOCKETS_PER_KERNEL`` websockets per kernel (a page has one);
* the websocket, to the page: only the messages a widget page needs (``PAGE_MESSAGES``):
  neither ``stream`` (the kernel's stderr carries the traceback of any error in a widget
  callback, with the server's file paths) nor ``error``. Voila's websocket handler reads the
  header of every binary message it passes to a page as if it were of the v1 websocket
  protocol; for a client of the older protocol (any script can be one) it takes the first 8
  bytes for a count of some 10^17 offsets and starts listing them: the server's event loop
  never comes back, for every student. Here each protocol's header is read as that protocol
  lays it out (``message_type``);
* what a client may send in one piece, a request body or a websocket message: at most
  ``MAX_INCOMING_BYTES`` (tornado holds up to 100 MB in memory by default). The app takes no
  uploads (its PNG and SVG buttons save in the browser), the only request with a body Voila
  expects is the page's shutdown beacon, which has none, and a page's widget messages are a
  few hundred bytes; a larger message closes that page's connection;
* as a JupyterHub service (``jupyterhub_service``): a page only for a user logged in to the hub
  (``hub``); a request without the login is sent to the hub's, and gets no kernel (nor do the
  hub's own checks that the service is up, every minute);
* ``/musclelab/status``: the pool's counts as JSON (ready, starting, in_use, waiting, size,
  kernel_cap, refused, kernels, started, stopped_for_memory, died), for the teacher, the tests
  and benchmarks/bench_class.py.

``voila_argv`` holds the rest of the settings of a class server (sources stripped, no
tracebacks, the template without CDN requests, a cell time limit, one address and port).
"""

from __future__ import annotations

import asyncio
import ipaddress
import json
import os
import struct
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import tornado.web
from jupyter_server.utils import url_path_join
from traitlets import Bool, List, Unicode
from voila.app import Voila
from voila.tornado.handler import TornadoVoilaHandler
from voila.tornado.kernel_websocket_handler import VoilaKernelWebsocketHandler

from . import JUPYTER_DATA, TEMPLATE, hub
from .kernels import CLIENT, ClassroomKernelManager
from .pool import PoolBusy, TooManyPages

# What ipywidgets 8, bqplot and anywidget front ends send on a kernel's websocket (checked in
# tests/browser/test_class_server.py): widget models are comms; kernel_info_request is the
# connection's first message.
WIDGET_MESSAGES = (
    "comm_open",
    "comm_close",
    "comm_msg",
    "comm_info_request",
    "kernel_info_request",
)
# The only comm a page opens: ipywidgets' control comm, to ask for every widget's state. The
# widgets themselves are opened by the kernel.
PAGE_COMM_TARGETS = ("jupyter.widget.control",)
MAX_COMM_OPENS = 4  # per websocket; a page opens one
MAX_SOCKETS_PER_KERNEL = 4  # a page has one; a reconnection overlaps its predecessor briefly
# What a widget page is sent (the replies to WIDGET_MESSAGES, the kernel's busy/idle, the
# kernel's widgets, and what an Output widget shows); no stream, no error.
PAGE_MESSAGES = (
    "status",
    "comm_open",
    "comm_msg",
    "comm_close",
    "comm_info_reply",
    "kernel_info_reply",
    "display_data",
    "update_display_data",
    "clear_output",
)
STATUS_PATH = "/musclelab/status"
MAX_INCOMING_BYTES = 1024 * 1024
V1_PROTOCOL = "v1.kernel.websocket.jupyter.org"
RETRY_AFTER_S = 30
# Dropped messages logged per connection as warnings; the rest at debug level.
LOGGED_DROPS = 5

Network = ipaddress.IPv4Network | ipaddress.IPv6Network


def _ip(text: str) -> ipaddress.IPv4Address | ipaddress.IPv6Address | None:
    try:
        addr = ipaddress.ip_address(text.strip())
    except ValueError:
        return None
    if isinstance(addr, ipaddress.IPv6Address) and addr.ipv4_mapped is not None:
        return addr.ipv4_mapped
    return addr


def parse_networks(texts: Iterable[str]) -> tuple[Network, ...]:
    """Addresses (a single host) or networks such as 10.0.0.0/8; ValueError naming a bad one."""
    out = []
    for text in texts:
        try:
            out.append(ipaddress.ip_network(text.strip(), strict=False))
        except ValueError:
            raise ValueError(f"not an IP address or network: {text!r}") from None
    return tuple(out)


def _within(addr, networks: Sequence[Network]) -> bool:
    return any(addr.version == net.version and addr in net for net in networks)


def client_address(peer: str, forwarded_for: str | None,
                   trusted: Sequence[Network] = ()) -> str:
    """Whom a request counts for: the address it came from, except from a trusted proxy, where
    it is the address the proxy names: the last one in X-Forwarded-For (proxies append the
    address they were reached from) that is not itself a trusted proxy. Anything else in the
    header is ignored (a client can write there what it likes). Each address counts on its own,
    IPv6 ones too (the machines of one network share its /64 prefix), an IPv4 address written
    as IPv6 (::ffff:a.b.c.d) as the IPv4 address."""
    addr = _ip(peer)
    if addr is None:
        return peer
    if forwarded_for and _within(addr, trusted):
        for entry in reversed(forwarded_for.split(",")):
            hop = _ip(entry)
            if hop is None:
                break
            addr = hop
            if not _within(hop, trusted):
                break
    return str(addr)


def too_many_pages_words(limit: int, grace_s: float) -> str:
    """The 429 answer's reason, in words for the student."""
    pages = "page" if limit == 1 else "pages"
    return (f"This computer already has {limit} {pages} of the app open, the most one "
            f"computer may have. Close one you no longer need, wait {grace_s:.0f} s, then "
            f"reload this page.")


class ClassroomPageHandler(TornadoVoilaHandler):
    """The app's page, always from the class pool, counted for the client's address."""

    _rendering: asyncio.Future | None = None
    _client_gone = False

    def should_use_rendered_notebook(self, *args, **kwargs) -> bool:
        return True

    def client(self) -> str:
        trusted = self.settings.get("musclelab_trusted_proxies", ())
        peer = self.request.remote_ip or ""
        forwarded = self.request.headers.get("X-Forwarded-For")
        addr = _ip(peer)
        if forwarded and not (addr is not None and _within(addr, trusted)):
            warned = self.settings.setdefault("musclelab_warned_forwarders", set())
            if peer not in warned:
                warned.add(peer)
                self.log.warning(
                    "class server: requests from %s come through a proxy (X-Forwarded-For); "
                    "they all count as that one address unless it is trusted "
                    "(musclelab serve --trusted-proxy %s)", peer, peer)
        return client_address(peer, forwarded, trusted)

    async def get(self, path=None):
        auth = self.settings.get("musclelab_hub_auth")
        if auth is not None and await hub.logged_in_user(auth, self) is None:
            self.redirect(hub.login_url(auth, self))  # no kernel for it
            return
        token = CLIENT.set(self.client())
        try:  # the rendering runs in a task of its own (with CLIENT), cancelled if the client goes
            self._rendering = asyncio.ensure_future(super().get(path))
        finally:
            CLIENT.reset(token)
        try:
            await self._rendering
        except TooManyPages as refused:
            grace = self.settings["kernel_manager"].grace
            raise tornado.web.HTTPError(
                429, reason=too_many_pages_words(refused.limit, grace)) from refused
        except PoolBusy as busy:
            raise tornado.web.HTTPError(
                503, reason="The class server is busy: every kernel is in use. "
                            "Please reload this page in a minute.") from busy
        except asyncio.CancelledError:
            if not self._client_gone:
                raise
            self._finished = True  # nobody to answer

    def on_connection_close(self) -> None:
        super().on_connection_close()
        if self._rendering is not None and not self._rendering.done():
            self._client_gone = True
            self._rendering.cancel()

    def write_error(self, status_code: int, **kwargs) -> None:
        if status_code in (429, 503):
            self.set_header("Retry-After", str(RETRY_AFTER_S))
        super().write_error(status_code, **kwargs)


def message_type(message, subprotocol: str | None) -> str | None:
    """The msg_type of a message on its way to a page (a dict, a JSON text, or the binary
    layout of the websocket protocol in use), or None where it cannot be read."""
    if isinstance(message, dict):
        return (message.get("header") or {}).get("msg_type")
    try:
        if isinstance(message, str):
            return json.loads(message)["header"]["msg_type"]
        if subprotocol == V1_PROTOCOL:
            # 8-byte little-endian count of offsets, the offsets; header between 2nd and 3rd
            (count,) = struct.unpack_from("<Q", message, 0)
            if not 3 <= count <= len(message) // 8:
                return None
            start, end = struct.unpack_from("<2Q", message, 8 * 2)
        else:
            # legacy: 4-byte big-endian count of parts, their offsets; the JSON message first
            (count,) = struct.unpack_from("!I", message, 0)
            if not 1 <= count <= len(message) // 4:
                return None
            offsets = struct.unpack_from(f"!{min(count, 2)}I", message, 4)
            start, end = offsets[0], offsets[1] if count > 1 else len(message)
            return json.loads(message[start:end])["header"]["msg_type"]
        return json.loads(message[start:end]).get("msg_type")
    except (ValueError, KeyError, TypeError, struct.error):
        return None


@dataclass(frozen=True)
class Incoming:
    """What the filter needs of a message from a page."""

    channel: str
    msg_type: str
    content: dict | None  # read only for comm_open


def _v1_parts(frame: bytes) -> tuple[str, list[bytes]] | None:
    """(channel, parts) of a v1 frame, its count and offsets checked before they are used."""
    if len(frame) < 8:
        return None
    (count,) = struct.unpack_from("<Q", frame, 0)
    if count < 2 or 8 * (count + 1) > len(frame):
        return None
    offsets = struct.unpack_from(f"<{count}Q", frame, 8)
    if offsets[0] != 8 * (count + 1) or list(offsets) != sorted(offsets) \
            or offsets[-1] > len(frame):
        return None
    channel = frame[offsets[0]:offsets[1]].decode()
    return channel, [frame[offsets[i]:offsets[i + 1]] for i in range(1, count - 1)]


def read_incoming(message, subprotocol: str | None) -> Incoming | None:
    """A message from a page, or None where it cannot be read (then it is dropped: the
    readers of jupyter_server would trust its counts)."""
    try:
        if isinstance(message, str):
            if subprotocol == V1_PROTOCOL:
                return None  # jupyter_server would read it as a binary frame
            msg = json.loads(message)
            channel = msg.get("channel") or "shell"
            header, content = msg["header"], msg.get("content")
        elif subprotocol == V1_PROTOCOL:
            split = _v1_parts(bytes(message))
            if split is None or not split[1]:
                return None
            channel, parts = split
            header = json.loads(parts[0])
            content = None
            if header.get("msg_type") == "comm_open":
                content = json.loads(parts[3]) if len(parts) > 3 else None
        else:
            frame = bytes(message)
            (count,) = struct.unpack_from("!I", frame, 0)
            if not 1 <= count or 4 * (count + 1) > len(frame):
                return None
            offsets = struct.unpack_from(f"!{count}I", frame, 4) + (len(frame),)
            if list(offsets) != sorted(offsets):
                return None
            msg = json.loads(frame[offsets[0]:offsets[1]])
            channel = msg.get("channel") or "shell"
            header, content = msg["header"], msg.get("content")
        msg_type = header["msg_type"]
        if not isinstance(channel, str) or not isinstance(msg_type, str):
            return None
        if content is not None and not isinstance(content, dict):
            return None
        return Incoming(channel, msg_type, content)
    except (ValueError, KeyError, TypeError, AttributeError, struct.error):
        return None


class ClassroomKernelWebsocketHandler(VoilaKernelWebsocketHandler):
    """Voila's kernel websocket, with what passes either way limited to what a widget page
    needs (see the module docstring), and each connection known to the kernel manager (which
    closes it with a sentence for the student when it ends the kernel)."""

    _comm_opens = 0
    _drops = 0
    _kernel = None

    def _manager(self):
        km = self.kernel_manager
        return km if isinstance(km, ClassroomKernelManager) else None

    async def get(self, kernel_id, *args, **kwargs):
        km = self._manager()
        if km is not None and km.sockets_of(kernel_id) >= MAX_SOCKETS_PER_KERNEL:
            raise tornado.web.HTTPError(
                429, reason=f"This lab already has {MAX_SOCKETS_PER_KERNEL} connections open.")
        return await super().get(kernel_id, *args, **kwargs)

    async def open(self, kernel_id):
        self._kernel = kernel_id
        km = self._manager()
        if km is not None:
            km.socket_opened(kernel_id, self)
        await super().open(kernel_id)

    def on_close(self):
        km = self._manager()
        if km is not None and self._kernel is not None:
            km.socket_closed(self._kernel, self)
        super().on_close()

    def refusal(self, message) -> str | None:
        """Why ``message`` from the page is dropped, or None if it may pass."""
        incoming = read_incoming(message, self.selected_subprotocol)
        if incoming is None:
            return "an unreadable message"
        if incoming.channel != "shell":
            return f"a {incoming.msg_type} message on the {incoming.channel} channel"
        if incoming.msg_type not in WIDGET_MESSAGES:
            return f"a {incoming.msg_type} message"
        if incoming.msg_type == "comm_open":
            target = (incoming.content or {}).get("target_name")
            if target not in PAGE_COMM_TARGETS:
                return f"a comm_open for {str(target)[:80]!r}"
            if self._comm_opens >= MAX_COMM_OPENS:
                return f"comm_open number {self._comm_opens + 1} on one connection"
            self._comm_opens += 1
        return None

    def on_message(self, message):
        why = self.refusal(message)
        if why is None:
            return super().on_message(message)
        self._drops += 1
        log = self.log.warning if self._drops <= LOGGED_DROPS else self.log.debug
        log("class server: dropped %s from a page of kernel %s", why, self._kernel)
        return None

    def write_message(self, message, binary: bool = False):
        if message_type(message, self.selected_subprotocol) not in PAGE_MESSAGES:
            return None
        return super(VoilaKernelWebsocketHandler, self).write_message(message, binary)


class StatusHandler(tornado.web.RequestHandler):
    """GET: the pool's counts as JSON."""

    def get(self):
        self.set_header("Content-Type", "application/json")
        self.set_header("Cache-Control", "no-store")
        self.finish(json.dumps(self.settings["kernel_manager"].status()))


class ClassroomVoila(Voila):
    """Voila for one notebook with ClassroomKernelManager, ClassroomPageHandler and the
    status page."""

    classes = [*Voila.classes, ClassroomKernelManager]

    trusted_proxies = List(
        Unicode(), config=True,
        help="Addresses or networks of proxies (e.g. JupyterHub's) whose X-Forwarded-For "
             "header names the client a page is counted for.")
    jupyterhub_service = Bool(
        False, config=True,
        help="Whether the server is a JupyterHub service: a page is only for the hub's "
             "logged-in users (musclelab.classroom.hub).")

    def init_settings(self):
        # Voila builds its own pre-heated manager (pool size 0: it starts nothing); the
        # class's manager takes its place before any handler sees it.
        settings = super().init_settings()
        self.kernel_manager = ClassroomKernelManager(
            parent=self,
            connection_dir=self.connection_dir,
            kernel_spec_manager=self.kernel_spec_manager,
            allowed_message_types=list(WIDGET_MESSAGES),
        )
        settings["kernel_manager"] = self.kernel_manager
        settings["musclelab_trusted_proxies"] = parse_networks(self.trusted_proxies)
        self.hub_auth = hub.hub_oauth() if self.jupyterhub_service else None
        settings["musclelab_hub_auth"] = self.hub_auth
        return settings

    def listen(self):
        listen = self.app.listen
        self.app.listen = lambda port, address=None: listen(
            port, address, max_body_size=MAX_INCOMING_BYTES,
            max_buffer_size=MAX_INCOMING_BYTES)
        return super().listen()

    def init_handlers(self):
        handlers = [(url_path_join(self.server_url, STATUS_PATH), StatusHandler)]
        if self.hub_auth is not None:  # where the hub sends a student back after the login
            handlers.append(hub.callback_route(self.hub_auth))
        replace = {TornadoVoilaHandler: ClassroomPageHandler,
                   VoilaKernelWebsocketHandler: ClassroomKernelWebsocketHandler}
        for spec in super().init_handlers():
            if spec[1] in replace:
                spec = (spec[0], replace[spec[1]], *spec[2:])
            handlers.append(spec)
        return handlers


def voila_argv(notebook: Path, *, port: int, ip: str, class_size: int, grace_s: float,
               timeout_s: float, base_url: str = "/", max_per_address: int = 4,
               kernel_memory_mb: int = 512, trusted_proxies: Sequence[str] = (),
               jupyterhub_service: bool = False) -> list[str]:
    """The command line of a class server for ``notebook``."""
    return [
        str(notebook),
        "--no-browser",
        f"--Voila.port={port}",
        f"--Voila.ip={ip}",
        f"--Voila.base_url={base_url}",
        "--Voila.port_retries=0",  # the advertised port or nothing
        f"--VoilaConfiguration.template={TEMPLATE}",
        "--VoilaConfiguration.allow_template_override=NO",
        "--VoilaConfiguration.allow_theme_override=NO",
        "--VoilaConfiguration.strip_sources=True",
        "--VoilaConfiguration.show_tracebacks=False",
        "--VoilaConfiguration.preheat_kernel=True",
        "--VoilaConfiguration.default_pool_size=0",  # Voila's own pool: none
        # The longest any cell of the app may run while a kernel is prepared.
        f"--VoilaExecutor.timeout={int(round(timeout_s))}",
        f"--ClassroomKernelManager.class_size={class_size}",
        f"--ClassroomKernelManager.grace={grace_s}",
        f"--ClassroomKernelManager.max_per_address={max_per_address}",
        f"--ClassroomKernelManager.kernel_memory={kernel_memory_mb}",
        *(f"--ClassroomVoila.trusted_proxies={proxy}" for proxy in trusted_proxies),
        f"--ClassroomVoila.jupyterhub_service={jupyterhub_service}",
    ]


def with_template_path(env: dict[str, str]) -> dict[str, str]:
    """``env`` with the package's template directory first on JUPYTER_PATH."""
    parts = [str(JUPYTER_DATA)] + [p for p in env.get("JUPYTER_PATH", "").split(os.pathsep)
                                   if p and p != str(JUPYTER_DATA)]
    return {**env, "JUPYTER_PATH": os.pathsep.join(parts)}


def serve(argv: list[str]) -> None:
    """Run the class server with Voila's command line ``argv`` until it is stopped."""
    os.environ.update(with_template_path(dict(os.environ)))
    ClassroomVoila.launch_instance(argv)

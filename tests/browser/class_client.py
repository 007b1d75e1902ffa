"""A cheap student for the class server (tests and benchmarks/bench_class.py): a plain HTTP
GET of the app's page, and the page's kernel websocket spoken by hand (tornado, asyncio), with
no browser. One process holds dozens of them.

It sends what the ipywidgets 8 front end sends: ``kernel_info_request`` first, the
``jupyter.widget.control`` comm (``comm_open`` + ``request_states``, answered by the state of
every widget), and ``comm_msg`` updates of a widget's state, as a slider does. It speaks the
websocket protocol browsers speak, v1 (binary frames: an 8-byte count, 8-byte offsets, the
channel, the message's JSON parts, its buffers), or on request the legacy one (no
subprotocol: JSON text frames, and binary frames with 4-byte counts for messages with
buffers), which any script may choose.
"""

from __future__ import annotations

import asyncio
import datetime
import json
import re
import struct
import threading
import time
import uuid
from dataclasses import dataclass

from jupyter_server.services.kernels.connection.base import (
    deserialize_msg_from_ws_v1,
    serialize_msg_to_ws_v1,
)
from tornado.httpclient import AsyncHTTPClient, HTTPClientError, HTTPRequest
from tornado.websocket import websocket_connect

CONTROL_TARGET = "jupyter.widget.control"
CONTROL_VERSION = "1.0.0"  # ipywidgets 8's control protocol
PROTOCOL_VERSION = "5.3"
V1 = "v1.kernel.websocket.jupyter.org"
LEGACY = "legacy"
_CONFIG = re.compile(r'<script id="jupyter-config-data" type="application/json">\s*(\{.*?\})\s*'
                     r"</script>", re.S)

# The page of a 24-strong class arriving at once comes from one client: allow them all at once.
AsyncHTTPClient.configure(None, max_clients=256)


@dataclass
class PageLoad:
    status: int
    seconds: float
    html: str
    kernel_id: str | None
    error: str = ""


def kernel_id_of(html: str) -> str | None:
    """The kernel id Voila wrote into the page (jupyter-config-data)."""
    match = _CONFIG.search(html)
    if not match:
        return None
    return json.loads(match.group(1)).get("kernelId")


async def load_page(url: str, timeout_s: float = 120.0, *, source: str | None = None,
                    headers: dict[str, str] | None = None) -> PageLoad:
    """GET the app's page; the time until its last byte. ``source``: the local address to
    connect from (any of 127.0.0.0/8 reaches a server on 127.0.0.1: a client of its own)."""
    t0 = time.perf_counter()
    try:
        response = await AsyncHTTPClient().fetch(
            HTTPRequest(url, request_timeout=timeout_s, connect_timeout=timeout_s,
                        network_interface=source, headers=headers))
    except HTTPClientError as err:
        body = err.response.body.decode(errors="replace") if err.response else ""
        return PageLoad(err.code, time.perf_counter() - t0, body, None, str(err))
    except OSError as err:
        return PageLoad(0, time.perf_counter() - t0, "", None, str(err))
    html = response.body.decode()
    return PageLoad(response.code, time.perf_counter() - t0, html, kernel_id_of(html))


def _decode_v1(frame: bytes) -> dict:
    channel, parts = deserialize_msg_from_ws_v1(frame)
    header, parent, metadata, content = (json.loads(p) for p in parts[:4])
    return {"header": header, "parent_header": parent, "metadata": metadata,
            "content": content, "channel": channel, "buffers": parts[4:]}


def _decode_binary(frame: bytes) -> dict:
    """A message with buffers, as jupyter_server sends it on the legacy protocol."""
    (count,) = struct.unpack("!I", frame[:4])
    offsets = list(struct.unpack(f"!{count}I", frame[4:4 + 4 * count])) + [len(frame)]
    msg = json.loads(frame[offsets[0]:offsets[1]].decode())
    msg["buffers"] = [frame[offsets[i]:offsets[i + 1]] for i in range(1, count)]
    return msg


class KernelSocket:
    """The websocket of one kernel: send messages, wait for the ones that come back."""

    def __init__(self, conn, protocol: str):
        self._conn = conn
        self.protocol = protocol
        self.session = uuid.uuid4().hex
        self.messages: list[dict] = []
        self._news = asyncio.Event()
        self.closed = False
        self._reader = asyncio.get_running_loop().create_task(self._read())

    @classmethod
    async def open(cls, base_url: str, kernel_id: str, timeout_s: float = 30.0,
                   protocol: str = V1, source: str | None = None) -> KernelSocket:
        """Connect as a page does (``protocol`` V1), or with the legacy protocol (LEGACY)."""
        ws_url = re.sub(r"^http", "ws", base_url.rstrip("/"))
        url = f"{ws_url}/api/kernels/{kernel_id}/channels?session_id={uuid.uuid4().hex}"
        conn = await asyncio.wait_for(
            websocket_connect(HTTPRequest(url, network_interface=source),
                              max_message_size=64 << 20,
                              subprotocols=[V1] if protocol == V1 else None), timeout_s)
        if protocol == V1 and conn.selected_subprotocol != V1:
            raise ConnectionError(f"the server did not accept {V1}")
        return cls(conn, protocol)

    async def _read(self) -> None:
        while True:
            frame = await self._conn.read_message()
            if frame is None:
                self.closed = True
                self._news.set()
                return
            if isinstance(frame, str):
                msg = json.loads(frame)
            elif self.protocol == V1:
                msg = _decode_v1(frame)
            else:
                msg = _decode_binary(frame)
            msg["received"] = time.perf_counter()
            self.messages.append(msg)
            self._news.set()

    @property
    def close_code(self) -> int | None:
        """The code the server closed the websocket with (None: open, or closed without)."""
        return self._conn.close_code

    @property
    def close_reason(self) -> str | None:
        return self._conn.close_reason

    def send_raw(self, frame: bytes) -> None:
        """Send a frame as it is (a hand-made, possibly broken, message)."""
        self._conn.write_message(frame, binary=True)

    def send(self, msg_type: str, content: dict, *, channel: str = "shell",
             metadata: dict | None = None) -> str:
        msg_id = uuid.uuid4().hex
        header = {"msg_id": msg_id, "username": "student", "session": self.session,
                  "date": datetime.datetime.now(datetime.timezone.utc).isoformat(),
                  "msg_type": msg_type, "version": PROTOCOL_VERSION}
        if self.protocol == V1:
            parts = [json.dumps(p).encode() for p in (header, {}, metadata or {}, content)]
            self._conn.write_message(serialize_msg_to_ws_v1(parts, channel), binary=True)
        else:
            self._conn.write_message(json.dumps({
                "header": header, "parent_header": {}, "metadata": metadata or {},
                "content": content, "channel": channel, "buffers": [],
            }))
        return msg_id

    async def wait_for(self, predicate, timeout_s: float = 30.0, start: int = 0) -> dict:
        """The first message (from index ``start``) for which ``predicate`` holds."""
        loop = asyncio.get_running_loop()
        end = loop.time() + timeout_s
        seen = start
        while True:
            for msg in self.messages[seen:]:
                if predicate(msg):
                    return msg
            seen = len(self.messages)
            if self.closed:
                raise ConnectionError("the kernel websocket closed")
            left = end - loop.time()
            if left <= 0:
                raise TimeoutError(f"no such message within {timeout_s:.0f} s")
            self._news.clear()
            try:
                await asyncio.wait_for(self._news.wait(), left)
            except asyncio.TimeoutError:
                pass

    def answers_to(self, msg_id: str) -> list[dict]:
        return [m for m in self.messages if m.get("parent_header", {}).get("msg_id") == msg_id]

    async def reply(self, msg_id: str, timeout_s: float = 30.0) -> dict:
        """The shell reply to ``msg_id``."""
        return await self.wait_for(
            lambda m: m.get("parent_header", {}).get("msg_id") == msg_id
            and m.get("channel") == "shell", timeout_s)

    async def idle_after(self, msg_id: str, timeout_s: float = 30.0) -> dict:
        """The kernel's "idle" status after it handled ``msg_id`` (everything it sent in
        answer came before)."""
        return await self.wait_for(
            lambda m: m.get("parent_header", {}).get("msg_id") == msg_id
            and m["header"]["msg_type"] == "status"
            and m["content"].get("execution_state") == "idle", timeout_s)

    async def close(self) -> None:
        self._conn.close()
        self._reader.cancel()
        await asyncio.gather(self._reader, return_exceptions=True)


async def widget_states(sock: KernelSocket, timeout_s: float = 30.0) -> dict:
    """Every widget's state, asked for as the ipywidgets front end asks on page load:
    {model_id: {"model_name": ..., "state": {...}}}."""
    comm_id = uuid.uuid4().hex
    start = len(sock.messages)
    sock.send("comm_open", {"comm_id": comm_id, "target_name": CONTROL_TARGET, "data": {}},
              metadata={"version": CONTROL_VERSION})
    sock.send("comm_msg", {"comm_id": comm_id, "data": {"method": "request_states"}})
    msg = await sock.wait_for(
        lambda m: m["header"]["msg_type"] == "comm_msg"
        and m["content"].get("comm_id") == comm_id
        and m["content"].get("data", {}).get("method") == "update_states",
        timeout_s, start=start)
    return msg["content"]["data"]["states"]


def find_widget(states: dict, model_name: str, css_class: str) -> str:
    """The model id of the widget of ``model_name`` with ``css_class`` among its classes."""
    for model_id, widget in states.items():
        if (widget["model_name"] == model_name
                and css_class in widget["state"].get("_dom_classes", ())):
            return model_id
    raise LookupError(f"no {model_name} with class {css_class!r} among {len(states)} widgets")


def set_state(sock: KernelSocket, model_id: str, state: dict) -> str:
    """Send a widget state change, as a front end does when a slider moves."""
    return sock.send("comm_msg", {"comm_id": model_id,
                                  "data": {"method": "update", "state": state,
                                           "buffer_paths": []}})


async def get_json(url: str, timeout_s: float = 10.0, source: str | None = None) -> dict:
    response = await AsyncHTTPClient().fetch(HTTPRequest(url, request_timeout=timeout_s,
                                                         network_interface=source))
    return json.loads(response.body)


def run_apart(coro, timeout_s: float = 300.0):
    """Run a scenario in an event loop of its own, in a thread of its own (Playwright's sync
    API keeps one in the calling thread); its result, or its exception raised here."""
    outcome = {}

    def target():
        try:
            outcome["value"] = asyncio.run(coro)
        except BaseException as exc:  # noqa: BLE001 - re-raised below
            outcome["error"] = exc

    worker = threading.Thread(target=target)
    worker.start()
    worker.join(timeout=timeout_s)
    assert not worker.is_alive(), "class_client scenario hung"
    if "error" in outcome:
        raise outcome["error"]
    return outcome.get("value")

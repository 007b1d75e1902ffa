"""``musclelab serve``'s options and errors (the server itself: tests/browser/
test_class_server.py), and how the class server reads messages on their way to a page."""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from musclelab.cli import main


def _fails(argv, capsys, words: str) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("musclelab: error: ") and "\n" not in err, err
    assert words in err, err


@pytest.mark.parametrize(("argv", "words"), [
    (["--class-size", "0"], "class size must be from 1 to 500, got 0"),
    (["--class-size", "many"], "class size must be a whole number from 1 to 500, got 'many'"),
    (["--port", "70000"], "port must be from 1 to 65535, got 70000"),
    (["--ip", "the-lab"], "address must be an IP address such as 127.0.0.1"),
    (["--base-url", "/a b/"], "base URL must be a path such as / or /services/musclelab/"),
    (["--grace", "-5"], "grace period must be from 0 to 86400 s, got -5"),
    (["--timeout", "nan"], "cell timeout must be a number of seconds from 1 to 3600, got 'nan'"),
    # float() and int() read these; nobody means them (reliability issue 3, finding 9)
    (["--port", "88_66"], "port must be a whole number from 1 to 65535, got '88_66'"),
    (["--class-size", "\u0663\u0660"],
     "class size must be a whole number from 1 to 500, got '\u0663\u0660'"),
    (["--grace", "3_0"], "grace period must be a number of seconds from 0 to 86400, got '3_0'"),
    (["--notebook", "no-such.ipynb"], "--notebook: no such notebook: no-such.ipynb"),
    (["--max-pages-per-address", "-1"], "pages per address must be from 0 to 500, got -1"),
    (["--kernel-memory", "100"], "kernel memory must be from 256 to 65536 MB, got 100"),
    (["--kernel-memory", "1e9"],
     "kernel memory must be a whole number from 256 to 65536 MB, got '1e9'"),
    (["--trusted-proxy", "the-hub"],
     "trusted proxy must be an IP address or network such as 127.0.0.1 or 10.0.0.0/8, "
     "got 'the-hub'"),
])
def test_bad_options_are_one_line_errors(argv, words, capsys):
    _fails(["serve", *argv], capsys, words)


def test_a_port_in_use_is_named(capsys):
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        _fails(["serve", "--port", str(port)], capsys, f"--port: {port} is already in use")


def test_the_command_imports_no_server_stack_until_it_serves():
    code = ("import sys, musclelab.cli, musclelab.classroom.command; "
            "print(sorted({m.split('.')[0] for m in sys.modules} & "
            "{'voila', 'jupyter_server', 'tornado', 'ipywidgets', 'bqplot'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


# --- message_type: the header of a message on its way to a page --------------------------------


def _message(msg_type: str) -> dict:
    return {"header": {"msg_type": msg_type, "msg_id": "1"}, "parent_header": {},
            "metadata": {}, "content": {"code": "x = 1"}, "channel": "iopub"}


def test_message_type_reads_every_layout():
    from jupyter_client.session import Session
    from jupyter_server.services.kernels.connection.base import (
        serialize_binary_message,
        serialize_msg_to_ws_v1,
    )

    from musclelab.classroom.server import V1_PROTOCOL, message_type

    msg = _message("execute_input")
    assert message_type(msg, None) == "execute_input"
    assert message_type(json.dumps(msg), None) == "execute_input"
    legacy = serialize_binary_message({**msg, "buffers": [b"\x00" * 64]})
    assert message_type(legacy, None) == "execute_input"
    parts = Session().serialize({k: msg[k] for k in ("header", "parent_header", "metadata",
                                                      "content")})
    v1 = serialize_msg_to_ws_v1(parts[2:] + [b"\x00" * 64], "iopub")  # past ident and HMAC
    assert message_type(v1, V1_PROTOCOL) == "execute_input"
    assert message_type(legacy, V1_PROTOCOL) is None  # read with the wrong layout: unknown


def test_message_type_of_garbage_is_none_at_once():
    """Voila 0.5.13 reads the first 8 bytes of a legacy binary message as a count of offsets
    and builds a list that long (some 10^17 for a real message): the server hangs."""
    from musclelab.classroom.server import V1_PROTOCOL, message_type

    t0 = time.perf_counter()
    for frame in (b"\x00\x00\x00\x02" + b"\xff" * 64, b"\xff" * 7, b"", "not json", {}):
        for protocol in (None, V1_PROTOCOL):
            assert message_type(frame, protocol) is None
    assert time.perf_counter() - t0 < 0.5


# --- the limits on one client, and what the server tells a page --------------------------------


def test_the_limits_reach_voila_s_command_line():
    from musclelab.classroom.server import voila_argv

    argv = voila_argv(Path("app.ipynb"), port=1, ip="127.0.0.1", class_size=3, grace_s=1.0,
                      timeout_s=5.0, max_per_address=2, kernel_memory_mb=300,
                      trusted_proxies=["127.0.0.1/32", "10.0.0.0/8"])
    assert "--ClassroomKernelManager.max_per_address=2" in argv
    assert "--ClassroomKernelManager.kernel_memory=300" in argv
    assert [a for a in argv if "trusted_proxies" in a] == [
        "--ClassroomVoila.trusted_proxies=127.0.0.1/32",
        "--ClassroomVoila.trusted_proxies=10.0.0.0/8"]


@pytest.mark.parametrize(("peer", "forwarded", "client"), [
    ("10.1.2.3", None, "10.1.2.3"),
    ("10.1.2.3", "192.0.2.7", "10.1.2.3"),  # not from a trusted proxy: the header is ignored
    ("127.0.0.1", "192.0.2.7", "192.0.2.7"),
    ("127.0.0.1", "192.0.2.7,127.0.0.1", "192.0.2.7"),  # a proxy behind a trusted proxy
    ("127.0.0.1", "6.6.6.6, 192.0.2.7", "192.0.2.7"),  # what the client wrote itself: ignored
    ("127.0.0.1", "192.0.2.7, not-an-address", "127.0.0.1"),
    ("127.0.0.1", "", "127.0.0.1"),
    ("::ffff:127.0.0.1", "192.0.2.7", "192.0.2.7"),  # IPv4 as IPv6: the same address
    ("2001:db8:1:2:aaaa:0:0:1", None, "2001:db8:1:2:aaaa::1"),  # one each, in one form
    ("127.0.0.1", "2001:db8:1:2:bbbb::9", "2001:db8:1:2:bbbb::9"),  # the same /64: apart
])
def test_whom_a_page_counts_for(peer, forwarded, client):
    from musclelab.classroom.server import client_address, parse_networks

    assert client_address(peer, forwarded, parse_networks(["127.0.0.1"])) == client


def test_a_hub_service_knows_it_is_one():
    """JupyterHub names the service in the environment of the command it starts."""
    from musclelab.classroom.hub import is_hub_service
    from musclelab.classroom.server import voila_argv

    assert is_hub_service({}) is False
    assert is_hub_service({"JUPYTERHUB_SERVICE_NAME": ""}) is False
    assert is_hub_service({"JUPYTERHUB_SERVICE_NAME": "musclelab"}) is True
    argv = voila_argv(Path("app.ipynb"), port=1, ip="127.0.0.1", class_size=3, grace_s=1.0,
                      timeout_s=5.0, jupyterhub_service=True)
    assert "--ClassroomVoila.jupyterhub_service=True" in argv


def test_a_hub_service_without_jupyterhub_says_so(monkeypatch, capsys):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "jupyterhub" else real(name, *a))
    monkeypatch.setenv("JUPYTERHUB_SERVICE_NAME", "musclelab")

    def serve(argv):
        raise AssertionError("served without jupyterhub")

    monkeypatch.setattr("musclelab.classroom.server.serve", serve)
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    _fails(["serve", "--port", str(port)], capsys,
           "needs the jupyterhub package in its environment: pip install 'musclelab[hub]'")


def test_the_sentences_for_a_student_fit_where_they_go():
    from musclelab.classroom.kernels import ENDED
    from musclelab.classroom.server import too_many_pages_words

    for code, words in ENDED.values():
        assert 4000 <= code < 4100  # what the page template shows
        assert len(words.encode()) <= 123  # a websocket close reason
        assert "Reload this page" in words
    assert too_many_pages_words(1, 30.0).startswith("This computer already has 1 page of")
    assert "4 pages" in too_many_pages_words(4, 30.0)
    assert too_many_pages_words(4, 30.0).isascii()  # an HTTP reason phrase


def test_messages_from_a_page_are_read_without_trusting_their_counts():
    from jupyter_server.services.kernels.connection.base import (
        serialize_binary_message,
        serialize_msg_to_ws_v1,
    )

    from musclelab.classroom.server import V1_PROTOCOL, read_incoming

    header = {"msg_type": "comm_open", "msg_id": "1"}
    content = {"comm_id": "c", "target_name": "jupyter.widget.control"}
    parts = [json.dumps(p).encode() for p in (header, {}, {}, content)]
    v1 = read_incoming(serialize_msg_to_ws_v1(parts, "shell"), V1_PROTOCOL)
    assert (v1.channel, v1.msg_type, v1.content) == ("shell", "comm_open", content)
    msg = {"header": header, "parent_header": {}, "metadata": {}, "content": content,
           "channel": "control"}
    text = read_incoming(json.dumps(msg), None)
    assert (text.channel, text.msg_type) == ("control", "comm_open")
    legacy = read_incoming(serialize_binary_message({**msg, "buffers": [b"\x00" * 8]}), None)
    assert (legacy.channel, legacy.msg_type) == ("control", "comm_open")
    assert read_incoming(json.dumps(msg), V1_PROTOCOL) is None  # v1 frames are binary

    t0 = time.perf_counter()
    for frame in (b"\xff" * 8 + b"\x00" * 64, b"\x7f\xff\xff\xff" + b"\x00" * 64, b"",
                  b"\x03" + b"\x00" * 7 + b"\xff" * 24, "not json", "[1, 2]", b"\x00" * 3):
        for protocol in (None, V1_PROTOCOL):
            assert read_incoming(frame, protocol) is None
    assert time.perf_counter() - t0 < 0.5

"""The dated record of what the benchmarks printed: ``benchmarks/RESULTS.md``.

Each benchmark runs inside :func:`recorded`, which passes what it prints through to the terminal
and, when the run ends without an error, writes it as that benchmark's section of RESULTS.md
(replacing the section an earlier run wrote): the date, the machine, the command and the output
as printed. The README quotes a few of these figures; how they were reached is in the commit
messages.
"""

from __future__ import annotations

import contextlib
import datetime
import io
import os
import platform
import re
import shlex
import sys
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "RESULTS.md"
HEADER = """# Benchmark results

What each benchmark printed the last time it ran to the end on this project's machine, with the
date, the machine and the command (each benchmark writes its own section: `benchmarks/results.py`).
Figures vary between runs: by some 10 % on a quiet machine, up to twice as much when the
virtual machine is slowed from outside (the LSODA column of bench_solver.py and the isometric
lab's update in bench_ui_kernel.py do the same work every time: read the others against them).
"""


def machine() -> str:
    """One line about this machine and the Python stack."""
    import numpy

    cpu = ""
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    return (f"{platform.machine()}, {os.cpu_count()} cores{', ' + cpu if cpu else ''}; "
            f"{platform.system()} {platform.release()}; Python {platform.python_version()}, "
            f"numpy {numpy.__version__}")


def write_section(name: str, command: str, output: str, path: Path = RESULTS) -> None:
    """Replace (or add) the section ``name`` of ``path`` with this run's output."""
    text = path.read_text(encoding="utf-8") if path.exists() else HEADER
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    section = (f"<!-- {name} -->\n## {name}\n\n{stamp}, {machine()}.\n\n"
               f"    {command}\n\n```text\n{output.rstrip()}\n```\n<!-- /{name} -->\n")
    pattern = re.compile(rf"<!-- {re.escape(name)} -->\n.*?<!-- /{re.escape(name)} -->\n", re.S)
    if pattern.search(text):
        text = pattern.sub(lambda _: section, text)
    else:
        text = text.rstrip() + "\n\n" + section
    path.write_text(text, encoding="utf-8")


class _Tee(io.TextIOBase):
    def __init__(self, stream):
        self.stream, self.buffer = stream, io.StringIO()

    def write(self, text):
        self.stream.write(text)
        self.buffer.write(text)
        return len(text)

    def flush(self):
        self.stream.flush()


@contextlib.contextmanager
def recorded(name: str | None = None, argv=None):
    """Print as usual; at a clean end, write what was printed as the section ``name`` (by
    default the script's name and its arguments: ``bench_ui.py --preheat``)."""
    argv = sys.argv if argv is None else argv
    if name is None:
        name = " ".join([Path(argv[0]).name, *argv[1:]])
    command = ".venv/bin/python " + " ".join(shlex.quote(a) for a in
                                             [f"benchmarks/{Path(argv[0]).name}", *argv[1:]])
    tee = _Tee(sys.stdout)
    with contextlib.redirect_stdout(tee):
        yield
    write_section(name, command, tee.buffer.getvalue())

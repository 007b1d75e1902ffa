"""A kernel's memory, read from Linux's /proc, and the hard limit on its address space.

The class server stops a kernel whose resident memory (RSS, what ``ps`` shows) passes the
ceiling it was given (``kernels.ClassroomKernelManager.kernel_memory``), looking every second.
A single allocation can outrun a look, so each kernel's address space is also capped
(``RLIMIT_AS``, set from the server with ``prlimit``) at what it was once the app had run plus
the ceiling: an allocation that would take it further fails at once with MemoryError in that
kernel. The cap is relative because numpy, scipy and OpenBLAS reserve address space far beyond
what they use (an app kernel maps about 1.1 GB and uses about 150 MB); a fixed cap low enough to
matter would stop kernels that are fine.
"""

from __future__ import annotations

import os
import resource

PAGE_BYTES = os.sysconf("SC_PAGE_SIZE") if hasattr(os, "sysconf") else 4096


def _statm(pid: int) -> list[int] | None:
    try:
        with open(f"/proc/{pid}/statm") as f:
            return [int(v) for v in f.read().split()]
    except (OSError, ValueError):
        return None


def rss_bytes(pid: int) -> int | None:
    """Resident memory of process ``pid`` in bytes, or None where it cannot be read (gone,
    not Linux)."""
    fields = _statm(pid)
    return fields[1] * PAGE_BYTES if fields and len(fields) > 1 else None


def address_space_bytes(pid: int) -> int | None:
    """Size of the address space of process ``pid`` in bytes (VmSize), or None."""
    fields = _statm(pid)
    return fields[0] * PAGE_BYTES if fields else None


def cap_address_space(pid: int, limit_bytes: int) -> bool:
    """Cap the address space of process ``pid`` (its soft and hard RLIMIT_AS) at
    ``limit_bytes``; False where that cannot be done (no prlimit, another user's process)."""
    if not hasattr(resource, "prlimit"):
        return False
    try:
        resource.prlimit(pid, resource.RLIMIT_AS, (limit_bytes, limit_bytes))
    except (OSError, ValueError):
        return False
    return True

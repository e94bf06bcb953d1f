"""A process's name as ``top`` and ``ps -o comm`` show it (Linux ``prctl(PR_SET_NAME)``).

The launcher's forked children would otherwise all show the launcher's name, and a child
started as ``python -m uucv agent ...`` shows ``python``: a user could not tell which
process is vehicle 3.  setproctitle (which can also rewrite the command line ``ps aux``
shows) is not a dependency of uucv, so only the kernel's 15-character name is set, through
the C library; elsewhere than Linux this does nothing.
"""

from __future__ import annotations

import ctypes

#: ``prctl`` option: set the calling thread's name (``/proc/self/comm``).
_PR_SET_NAME = 15
#: The kernel keeps this many bytes of the name (16 with the terminating NUL).
NAME_BYTES = 15


def process_name(role: str) -> str:
    """The name of a uucv process in ``top``: ``uucv-world``, ``uucv-agent-3``,
    ``uucv-agents-0-4`` for the role ``world``, ``agent 3``, ``agents 0-4``."""
    return "uucv-" + "-".join(role.split())


def set_process_name(role: str) -> None:
    """Name this process after ``role`` (:func:`process_name`, cut to 15 bytes)."""
    name = process_name(role).encode()[:NAME_BYTES]
    try:
        ctypes.CDLL(None).prctl(_PR_SET_NAME, ctypes.c_char_p(name), 0, 0, 0)
    except (OSError, AttributeError):  # no C library prctl: not Linux
        pass

"""Local TCP ports: a free one for a server this process starts (the run's router, a
rerun viewer), and whether something listens on one."""

from __future__ import annotations

import socket


def free_port() -> int:
    """A TCP port on 127.0.0.1 that is free now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def accepts(host: str, port: int, *, timeout_s: float = 1.0) -> bool:
    """Whether a TCP connection to ``host:port`` is accepted within ``timeout_s`` s."""
    try:
        with socket.create_connection((host, port), timeout=timeout_s):
            return True
    except OSError:
        return False

"""Subscriber callbacks through ``bus.direct`` add no thread per subscription (zenoh-python's
default runs each plain callable in its own Python thread: 200 one-vehicle agents of a long
chain held about 10,000 threads)."""

from __future__ import annotations

import os
import threading
import time

from uucv.runtime import bus
from uucv_common.ports import free_port

KEYS = 24


def os_threads() -> int:
    return len(os.listdir("/proc/self/task"))


def subscribe_and_count(wrap) -> tuple[int, list[int]]:
    """Threads added by KEYS subscriptions made with ``wrap``, and the samples each got."""
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    router = bus.open_session(bus.Connection(listen=(endpoint,)).zenoh_config())
    client = bus.open_session(bus.Connection(connect=(endpoint,)).zenoh_config())
    got = [0] * KEYS
    lock = threading.Lock()
    subs = []
    try:
        before = os_threads()

        def receiver(i):
            def on_sample(sample):
                with lock:
                    got[i] += 1
            return on_sample

        subs = [client.declare_subscriber(f"test/threads/{i}", wrap(receiver(i)))
                for i in range(KEYS)]
        added = os_threads() - before
        publishers = [bus.publisher(router, f"test/threads/{i}") for i in range(KEYS)]
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline:  # until every key was delivered at least once
            for p in publishers:
                p.put(b"x")
            time.sleep(0.05)
            with lock:
                if min(got) > 0:
                    break
        for p in publishers:
            p.undeclare()
        return added, list(got)
    finally:
        for s in subs:
            s.undeclare()
        client.close()
        router.close()


def test_direct_callbacks_add_no_thread_per_subscription():
    added, got = subscribe_and_count(bus.direct)
    assert min(got) > 0  # every subscription received
    assert added < KEYS // 2


def test_plain_callables_do_add_a_thread_each():
    """The reason for bus.direct: if zenoh-python stops doing this, bus.direct can go."""
    added, got = subscribe_and_count(lambda f: f)
    assert min(got) > 0
    assert added >= KEYS

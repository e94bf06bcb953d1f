"""The distributed runtime: the wire, the Zenoh bus, the node base class, the launcher."""

"""The uucv version, in the base layer so that every layer may name it (``uucv.__version__``
is this; pyproject.toml declares the same, tests/runtime/test_configuration.py holds them
equal)."""

VERSION = "0.1.0"

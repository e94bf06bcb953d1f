"""What every uucv process shares, below the process shells and the CLI.

- :mod:`uucv_common.errors`: :class:`UucvError`, the base of every bad-input error but
  fuzzylang's (which has its own, ``fuzzylang.FuzzyError``). It imports nothing of uucv, so the
  pure packages (world, agents) can raise it.
- :mod:`uucv_common.mission`: the mission file schema, read by the in-process run and by every
  process of the distributed run. It sits above the pure core (it builds their parameter types).

This ``__init__`` imports none of them, so importing one never pulls in the others.
"""

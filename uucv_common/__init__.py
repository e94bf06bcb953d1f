"""The base every other part of uucv stands on (above fuzzylang, which stands alone):

- :mod:`uucv_common.errors`: :class:`UucvError`, the base of every bad-input error but the rule
  language's (``fuzzylang.FuzzyError`` has its own);
- :mod:`uucv_common.strict_yaml` and :mod:`uucv_common.section`: YAML read strictly (a text
  read before comes from :mod:`uucv_common.yaml_cache`, without PyYAML), and the
  field-by-field checks that name the file and the dotted field (the mission schema, gains and
  tuning files use them); :mod:`uucv_common.limits`: the bounds they check against;
- :mod:`uucv_common.files`: files written whole or not at all;
- :mod:`uucv_common.numba_support`: what the two compiled kernels share;
- :mod:`uucv_common.progress`: the one progress line; :mod:`uucv_common.interrupts`: Ctrl-C
  and SIGTERM as one interrupt; :mod:`uucv_common.process_name`: a process's name in ps/top.

This ``__init__`` imports none of them, so importing one never pulls in the others.
"""

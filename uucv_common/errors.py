"""The one exception type the command line turns into a clean message."""


class UucvError(Exception):
    """Bad user input (a rule file, a mission YAML, a wire message, a CLI flag).

    ``str(error)`` is the message shown to the user.  Its first line names the file and the
    field (``missions/paper.yaml: vehicles.count: expected an integer >= 1, got 'five'``);
    rule-file errors add the offending source line and a caret under the column.
    Subclasses: ``uucv.mission.MissionError``, ``agents.gains.GainsError``, ...
    Rule files are the exception: fuzzylang imports nothing of the project, so its
    ``fuzzylang.errors.FuzzyError`` is not one of them; ``uucv.guard`` reports both.
    """


class YamlError(UucvError):
    """A YAML document that is malformed, ambiguous or too large to expand (raised by
    :mod:`uucv_common.strict_yaml`; here so that catching it does not import PyYAML)."""

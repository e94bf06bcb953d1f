"""A strict YAML reader for mission and gains files: hostile input fails fast, in one line.

``load_yaml(text, source)`` is ``yaml.safe_load`` with four changes, each raising
:class:`YamlError` (``file: field: problem`` or ``file: line L, column C: problem``):

* numbers follow YAML 1.2's core schema: ``1e-2`` is the number 0.01 (YAML 1.1 reads it as a
  string), ``1:00`` is the string "1:00" (YAML 1.1 reads 60), ``010`` is ten, and ``0x1f``,
  ``0o17``, ``.inf``, ``.nan`` keep their meaning;
* a key repeated in one mapping is an error at any depth (YAML 1.1 lets the last one win);
* documents nested deeper than :data:`MAX_DEPTH` are refused while they are read (no
  ``RecursionError``);
* aliases may not expand the document beyond :data:`MAX_NODES` nodes (a "billion laughs" file is
  refused in milliseconds, before anything is built).

The text is scanned and parsed by libyaml when PyYAML was built with it (:data:`FAST`; about
12x faster on a 700-line gains file), and the events are composed into nodes in Python, so
the depth limit, the YAML 1.2 numbers and the checks above are the same on either path; only
the wording of a syntax error differs.  Without libyaml the pure-Python reader is used.
"""

from __future__ import annotations

import re

import yaml
from yaml.composer import Composer, ComposerError
from yaml.constructor import ConstructorError, SafeConstructor
from yaml.nodes import MappingNode, ScalarNode, SequenceNode
from yaml.resolver import Resolver

from uucv_common.errors import YamlError

#: Deepest nesting of mappings and sequences accepted (a mission needs 4).
MAX_DEPTH = 64
#: Most nodes a document may hold once its aliases are expanded (a mission has about 150).
MAX_NODES = 100_000

_INT = "tag:yaml.org,2002:int"
_FLOAT = "tag:yaml.org,2002:float"
_MERGE = "tag:yaml.org,2002:merge"
#: libyaml's wording when a document nests beyond its own limit.
_LIBYAML_DEPTH = "exceeded maximum nesting depth"
_INT_RE = re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$")
_FLOAT_RE = re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
                       r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$")


class _StrictComposing:
    """The depth limit while composing and YAML 1.2 integers, for either parser."""

    def compose_node(self, parent, index):  # noqa: D102 - PyYAML's hook
        self._depth = getattr(self, "_depth", 0) + 1
        try:
            if self._depth > MAX_DEPTH:
                event = self.peek_event()
                raise ComposerError(None, None, f"nested more than {MAX_DEPTH} levels deep",
                                    event.start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_yaml_int(self, node):  # noqa: D102 - YAML 1.2: no octal from a leading 0
        text = self.construct_scalar(node).replace("_", "")
        try:
            if text.startswith(("0x", "0o")):
                return int(text[2:], 16 if text[1] == "x" else 8)
            return int(text, 10)
        except ValueError:  # beyond the interpreter's digit limit (sys.get_int_max_str_digits)
            raise ConstructorError(None, None, f"an integer of {len(text):,} digits is far "
                                   "beyond any value a field takes", node.start_mark) from None


class StrictLoader(_StrictComposing, yaml.SafeLoader):
    """SafeLoader with YAML 1.2 numbers and a depth limit while composing (pure Python)."""

    yaml_implicit_resolvers = {
        first: [(tag, rx) for tag, rx in resolvers if tag not in (_INT, _FLOAT)]
        for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }


StrictLoader.add_implicit_resolver(_INT, _INT_RE, list("-+0123456789"))
StrictLoader.add_implicit_resolver(_FLOAT, _FLOAT_RE, list("-+.0123456789"))
StrictLoader.add_constructor(_INT, StrictLoader.construct_yaml_int)

try:
    from yaml._yaml import CParser
except ImportError:  # PyYAML built without libyaml
    CParser = None

#: True when libyaml scans and parses (:class:`FastStrictLoader`).
FAST = CParser is not None

if FAST:
    class FastStrictLoader(_StrictComposing, Composer, CParser, SafeConstructor, Resolver):
        """libyaml's scanner and parser; composing (with the depth limit), resolving and
        constructing as :class:`StrictLoader` in Python (PyYAML's ``CSafeLoader`` composes in C,
        which would bypass the depth limit)."""

        yaml_implicit_resolvers = StrictLoader.yaml_implicit_resolvers
        yaml_constructors = StrictLoader.yaml_constructors

        def __init__(self, stream):
            CParser.__init__(self, stream)
            SafeConstructor.__init__(self)
            Resolver.__init__(self)
            Composer.__init__(self)

    _LOADER = FastStrictLoader
else:
    _LOADER = StrictLoader


def load_yaml(text: str, source: str, *, loader_class=None):
    """Parse one YAML document strictly (see the module docstring); raises :class:`YamlError`.
    ``loader_class``: the default is libyaml's (:data:`FAST`) when present, else
    :class:`StrictLoader`."""
    loader = (loader_class or _LOADER)(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_tree(node, source)
        return loader.construct_document(node)
    except yaml.YAMLError as exc:
        raise YamlError(f"{source}: invalid YAML: {_problem(exc)}") from None
    except RecursionError:  # a safety net: MAX_DEPTH keeps well below the interpreter's limit
        raise YamlError(f"{source}: invalid YAML: nested too deeply") from None
    finally:
        loader.dispose()


def _problem(exc: yaml.YAMLError) -> str:
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    if problem == _LIBYAML_DEPTH:  # libyaml's own limit (1,000 levels), before ours applies
        problem = f"nested more than {MAX_DEPTH} levels deep"
    if mark is not None:
        return f"line {mark.line + 1}, column {mark.column + 1}: {problem}"
    return problem


def _check_tree(root, source: str) -> None:
    """Walk the node graph as if aliases were expanded: duplicate keys, size budget."""
    stack = [(root, "", 0)]
    visited = 0
    while stack:
        node, where, depth = stack.pop()
        visited += 1
        if visited > MAX_NODES or depth > MAX_DEPTH:
            mark = node.start_mark
            what = (f"expands to more than {MAX_NODES:,} values through aliases"
                    if visited > MAX_NODES else f"nests more than {MAX_DEPTH} levels through "
                    "aliases")
            raise YamlError(f"{source}: {where or '<top level>'}: the document {what} "
                            f"(line {mark.line + 1}); write the values out instead")
        if isinstance(node, SequenceNode):
            stack.extend((child, f"{where}[{i}]", depth + 1)
                         for i, child in enumerate(node.value))
        elif isinstance(node, MappingNode):
            _check_keys(node, where, source)
            for key, value in node.value:
                name = key.value if isinstance(key, ScalarNode) else "?"
                stack.append((value, f"{where}.{name}" if where else str(name), depth + 1))


def _check_keys(node: MappingNode, where: str, source: str) -> None:
    """A key written twice in one mapping is an error (merge keys ``<<`` excepted)."""
    first: dict[tuple[str, str], int] = {}
    for key, _ in node.value:
        if not isinstance(key, ScalarNode) or key.tag == _MERGE:
            continue
        line = key.start_mark.line + 1
        ident = (key.tag, key.value)
        if ident in first:
            name = f"{where}.{key.value}" if where else key.value
            raise YamlError(f"{source}: {name}: duplicate key (line {line}; first given on "
                            f"line {first[ident]}): give each field once")
        first[ident] = line

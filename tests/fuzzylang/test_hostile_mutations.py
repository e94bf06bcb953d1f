"""Mutation tests with the hostile probe's classes of input, on .fz and FLL files.

Beyond test_fuzz_parser's character and token edits: wrapping a condition in many
parentheses, repeating a condition into a long ``and``/``or`` chain, numbers replaced by
extremes (1e308, 1e-300, 1e999, nan, huge resolutions), stray Latin-1 or UTF-16 bytes.  The
properties: every input loads or raises a well-formed FuzzyError (never RecursionError,
MemoryError, OverflowError, ...), and ``uucv fuzzy convert`` never writes a file that
``uucv fuzzy check`` then rejects (a refused convert writes nothing).
"""

from __future__ import annotations

import re
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fuzzylang
from fuzzylang import fll
from uucv import cli

ROOT = Path(__file__).resolve().parents[2]
SOURCES = [p.read_text(encoding="utf-8") for p in sorted((ROOT / "missions" / "rules")
                                                         .glob("*.fz"))]
FLL_SOURCES = [fll.dumps(fuzzylang.loads(s)) for s in SOURCES]
EXTREMES = ["1e308", "-1e308", "1e-300", "1e999", "nan", "inf", "-0", "1000000000000",
            "100001", "0"]
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?")
CONDITION = {"fz": re.compile(r"\b(\w+) is (\w+)"), "fll": re.compile(r"\b(\w+) is (\w+)")}
SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture])
OPS = st.lists(st.tuples(st.integers(0, 4), st.integers(0, 10**6), st.integers(1, 600)),
               min_size=1, max_size=3)


def hostile(text: str, ops, fmt: str) -> str:
    """Apply the hostile mutation classes ``ops`` = [(kind, where, size), ...]."""
    for kind, where, size in ops:
        if kind == 0:  # wrap a condition in `size` parentheses
            found = list(CONDITION[fmt].finditer(text))
            if found:
                c = found[where % len(found)]
                text = text[:c.start()] + "(" * size + c.group() + ")" * size + text[c.end():]
        elif kind == 1:  # repeat a condition into a chain of `size` operands
            found = list(CONDITION[fmt].finditer(text))
            if found:
                c = found[where % len(found)]
                word = ("and", "or")[size % 2]
                text = (text[:c.start()] + f" {word} ".join([c.group()] * size)
                        + text[c.end():])
        elif kind == 2:  # a number becomes an extreme
            found = list(NUMBER.finditer(text))
            if found:
                n = found[where % len(found)]
                text = text[:n.start()] + EXTREMES[size % len(EXTREMES)] + text[n.end():]
        elif kind == 3:  # a resolution or Centroid divisions become huge
            text = re.sub(r"(resolution|Centroid) \d+", rf"\1 {10 ** (size % 14)}", text)
        else:  # a byte that is not UTF-8 (Latin-1 é or a UTF-16 BOM), decoded as the CLI would
            at = where % (len(text) + 1)
            text = text[:at] + ("\udce9" if size % 2 else "\udcff\udcfe") + text[at:]
    return text


def well_formed(err: fuzzylang.FuzzyError, source: str) -> None:
    lines = str(err).split("\n")
    assert lines[0] == err.short and err.short.startswith(source + ":")
    assert err.message and "\n" not in err.message


def load_or_error(text: str, fmt: str) -> None:
    source = f"hostile.{fmt}"
    try:
        system = (fuzzylang.loads(text, source, strict=False) if fmt == "fz"
                  else fll.loads(text, source))
        fuzzylang.compile(system)
    except fuzzylang.FuzzyError as err:  # compile errors (EngineError) included
        well_formed(err, source)


@SETTINGS
@given(st.sampled_from(SOURCES), OPS)
def test_hostile_fz_mutations_load_or_fail_cleanly(source, ops):
    text = hostile(source, ops, "fz")
    if any(0xD800 <= ord(ch) <= 0xDFFF for ch in text):
        text = text.encode("utf-8", "surrogateescape").decode("utf-8", "replace")
    load_or_error(text, "fz")


@SETTINGS
@given(st.sampled_from(FLL_SOURCES), OPS)
def test_hostile_fll_mutations_load_or_fail_cleanly(source, ops):
    text = hostile(source, ops, "fll")
    if any(0xD800 <= ord(ch) <= 0xDFFF for ch in text):
        text = text.encode("utf-8", "surrogateescape").decode("utf-8", "replace")
    load_or_error(text, "fll")


@settings(SETTINGS, max_examples=30)
@given(st.sampled_from(range(len(FLL_SOURCES))), OPS, st.booleans())
def test_convert_never_writes_what_check_rejects(tmp_path_factory, index, ops, raw_bytes):
    folder = tmp_path_factory.mktemp("convert")
    src, out = folder / "in.fll", folder / "out.fz"
    text = hostile(FLL_SOURCES[index], ops, "fll")
    if raw_bytes:  # the file holds the bad bytes themselves
        src.write_bytes(text.encode("utf-8", "surrogateescape"))
    else:
        src.write_text(text.encode("utf-8", "surrogateescape").decode("utf-8", "replace"),
                       encoding="utf-8")
    code = cli.main(["fuzzy", "convert", str(src), str(out)])
    if code == 0:
        assert cli.main(["fuzzy", "check", str(out)]) == 0
    else:
        assert code == 2 and not out.exists()
    assert sorted(p.name for p in folder.iterdir()) in (["in.fll"], ["in.fll", "out.fz"])

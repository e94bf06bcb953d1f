"""The on-disk parser cache and the fll_read/fll_rules import order."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from fuzzylang import cache_file, parser, parser_cache
from fuzzylang.syntax import ToSyntax

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted((ROOT / "missions" / "rules").glob("*.fz"))
EXTRA = [
    'system s\n    kind sugeno\ninput `a b` in [-1, 1] unit "u"\n    N = discrete((0, 1), (1, 0))\n'
    "output y in [0, 1]\n    c = constant(1)\n    l = linear(1, 2)\n    f = function(\"x\")\n"
    "rules r\n    and prod\n    activation highest 2\n    if (`a b` is very N or `a b` is any) "
    "then y is c with 0.5\n    table y\n        `a b` \\ `a b` N\n        N c\n",
]


def documents(lark) -> list:
    texts = [p.read_text(encoding="utf-8") for p in SOURCES] + EXTRA
    return [ToSyntax().transform(lark.parse(t + "\n")) for t in texts]


def entries(folder: Path) -> list[Path]:
    return sorted(folder.glob("*.lark-cache"))


def test_cached_and_uncached_parsers_parse_identically(tmp_path):
    uncached = parser.build_lark(cache_dir=None)
    stored = parser.build_lark(cache_dir=tmp_path)  # builds and stores
    assert len(entries(tmp_path)) == 1
    loaded = parser.build_lark(cache_dir=tmp_path)  # loads from the entry
    assert documents(loaded) == documents(uncached) == documents(stored)
    assert sorted(t.name for t in loaded.terminals) == sorted(t.name for t in uncached.terminals)


def test_the_loaded_parser_comes_from_the_cache(tmp_path, monkeypatch):
    parser.build_lark(cache_dir=tmp_path)

    def no_build(*args, **kwargs):
        raise AssertionError("built instead of loaded")

    monkeypatch.setattr(parser_cache, "Lark", type("L", (), {"__new__": no_build,
                                                             "load": parser_cache.Lark.load}))
    assert parser.build_lark(cache_dir=tmp_path).parse("system s\n")


@pytest.mark.parametrize("damage", ["truncate", "flip", "garbage", "empty", "other-key"])
def test_a_damaged_entry_is_rebuilt_silently(tmp_path, damage, capsys):
    parser.build_lark(cache_dir=tmp_path)
    (entry,) = entries(tmp_path)
    data = entry.read_bytes()
    damaged = {"truncate": data[: len(data) // 2],
               "flip": data[:-10] + bytes([data[-10] ^ 0xFF]) + data[-9:],
               "garbage": os.urandom(len(data)), "empty": b"",
               "other-key": data.replace(data[18:30], b"0" * 12, 1)}[damage]
    entry.write_bytes(damaged)
    lark = parser.build_lark(cache_dir=tmp_path)
    assert documents(lark) == documents(parser.build_lark(cache_dir=None))
    key = parser_cache.cache_key(parser.GRAMMAR_PATH.read_text(encoding="utf-8"),
                                 parser.LARK_OPTIONS)
    assert parser_cache._load(entry, key) is not None  # rewritten whole
    captured = capsys.readouterr()
    assert captured.err == captured.out == ""


def test_an_unwritable_cache_folder_only_costs_a_build(tmp_path, capsys):
    blocked = tmp_path / "file"
    blocked.write_text("not a folder")
    lark = parser.build_lark(cache_dir=blocked / "cache")  # mkdir fails: NotADirectoryError
    assert lark.parse("system s\n")
    assert capsys.readouterr().err == ""


def test_a_read_only_folder_is_not_written(tmp_path, monkeypatch):
    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(cache_file.tempfile, "mkstemp", refuse)
    assert parser.build_lark(cache_dir=tmp_path).parse("system s\n")
    assert list(tmp_path.iterdir()) == []


def test_the_environment_variable_chooses_or_disables_the_folder(tmp_path, monkeypatch):
    monkeypatch.setenv(cache_file.ENV, str(tmp_path))
    assert parser_cache.default_dir() == tmp_path
    monkeypatch.setenv(cache_file.ENV, "off")
    assert parser_cache.default_dir() is None
    monkeypatch.delenv(cache_file.ENV)
    assert parser_cache.default_dir() == Path(parser_cache.__file__).with_name("__pycache__")


def test_concurrent_starts_agree_and_leave_one_whole_entry(tmp_path):
    code = ("import fuzzylang, sys; s = fuzzylang.load(sys.argv[1]); "
            "print(len(s.rules), repr(s)[:80])")
    env = dict(os.environ, **{cache_file.ENV: str(tmp_path)})
    procs = [subprocess.Popen([sys.executable, "-c", code, str(SOURCES[0])], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(6)]
    results = [p.communicate(timeout=120) for p in procs]
    assert all(p.returncode == 0 for p in procs), results
    assert len({out for out, _ in results}) == 1 and all(err == "" for _, err in results)
    assert len(entries(tmp_path)) == 1 and not list(tmp_path.glob("*.tmp"))
    key = parser_cache.cache_key(parser.GRAMMAR_PATH.read_text(encoding="utf-8"),
                                 parser.LARK_OPTIONS)
    assert parser_cache._load(entries(tmp_path)[0], key) is not None


def test_fll_rules_does_not_import_the_reader():
    code = "import sys, fuzzylang.fll_rules; print('fuzzylang.fll_read' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60, check=True).stdout
    assert out.strip() == "False"
    source = (ROOT / "fuzzylang" / "fll_rules.py").read_text(encoding="utf-8")
    assert "import fuzzylang.fll_read" not in source and "from fuzzylang.fll_read" not in source

"""The cache of resolved rule files: the same systems and the same bits, no lark on a hit."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import fuzzylang
from fuzzylang import cache_file, system_cache

ROOT = Path(__file__).resolve().parents[2]
RULES = sorted((ROOT / "missions" / "rules").glob("*.fz"))


@pytest.fixture
def cache(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv(cache_file.ENV, str(folder))
    return folder


def entries(folder: Path) -> list[Path]:
    return sorted(folder.glob("fuzzylang-system-*.cache"))


@pytest.mark.parametrize("path", RULES, ids=lambda p: p.name)
def test_a_cached_system_is_the_parsed_system(cache, tmp_path, path):
    parsed = fuzzylang.load(path)  # parses and stores
    assert len(entries(cache)) == 1
    copy = tmp_path / "elsewhere.fz"
    copy.write_text(path.read_text(encoding="utf-8"), encoding="utf-8")
    cached = fuzzylang.load(copy)  # same text: the entry
    assert cached.source == str(copy) and parsed.source == str(path)
    assert cached == parsed and fuzzylang.dumps(cached) == fuzzylang.dumps(parsed)
    assert len(entries(cache)) == 1
    x = np.random.default_rng(0).uniform(-2, 2, (500, len(parsed.inputs)))
    fresh, again = fuzzylang.compile(parsed), fuzzylang.compile(cached)
    a, b = fuzzylang.infer(fresh, x), fuzzylang.infer(again, x)
    assert a.tobytes() == b.tobytes()


def test_a_hit_imports_no_lark(cache):
    code = ("import sys, json, fuzzylang; fuzzylang.load(sys.argv[1]); "
            "print(json.dumps('lark' in sys.modules))")
    env = dict(os.environ, **{cache_file.ENV: str(cache)})
    runs = [json.loads(subprocess.run([sys.executable, "-c", code, str(RULES[0])], cwd=ROOT,
                                      env=env, capture_output=True, text=True, check=True,
                                      timeout=120).stdout) for _ in range(2)]
    assert runs == [True, False]


def test_an_edit_is_parsed_and_errors_are_never_cached(cache, tmp_path):
    path = tmp_path / "r.fz"
    text = RULES[0].read_text(encoding="utf-8")
    path.write_text(text, encoding="utf-8")
    fuzzylang.load(path)
    path.write_text(text.replace("system ", "system edited_", 1), encoding="utf-8")
    assert fuzzylang.load(path).name.startswith("edited_")
    assert len(entries(cache)) == 2
    path.write_text(text + "\nrules broken\n    if nothing is here then\n", encoding="utf-8")
    for _ in range(2):
        with pytest.raises(fuzzylang.FuzzyError, match=r"r\.fz:\d+:\d+"):
            fuzzylang.load(path)
    assert len(entries(cache)) == 2


@pytest.mark.parametrize("damage", ["truncate", "flip", "garbage", "not-a-system"])
def test_a_damaged_entry_is_parsed_again(cache, damage):
    parsed = fuzzylang.load(RULES[0])
    (entry,) = entries(cache)
    data = entry.read_bytes()
    if damage == "truncate":
        entry.write_bytes(data[: len(data) // 2])
    elif damage == "flip":
        entry.write_bytes(data[:-10] + bytes([data[-10] ^ 0xFF]) + data[-9:])
    elif damage == "garbage":
        entry.write_bytes(b"\x00" * 300)
    else:  # a valid entry whose payload is not a System
        import hashlib
        import pickle

        payload = pickle.dumps({"not": "a system"})
        key = data[len(system_cache.MAGIC):len(system_cache.MAGIC) + 64]
        entry.write_bytes(system_cache.MAGIC + key + b"\n"
                          + hashlib.sha256(payload).hexdigest().encode() + b"\n" + payload)
    assert fuzzylang.dumps(fuzzylang.load(RULES[0])) == fuzzylang.dumps(parsed)


def test_off_writes_nothing_and_the_folder_stays_bounded(tmp_path, monkeypatch):
    monkeypatch.setenv(cache_file.ENV, "off")
    fuzzylang.load(RULES[0])
    assert system_cache.cache_dir() is None
    folder = tmp_path / "bounded"
    monkeypatch.setenv(cache_file.ENV, str(folder))
    monkeypatch.setattr(system_cache, "MAX_ENTRIES", 3)
    text = RULES[0].read_text(encoding="utf-8")
    for i in range(6):
        path = tmp_path / f"v{i}.fz"
        path.write_text(text.replace("system ", f"system v{i}_", 1), encoding="utf-8")
        fuzzylang.load(path)
    assert len(entries(folder)) == 3


def test_an_unwritable_folder_only_means_parsing(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv(cache_file.ENV, str(blocker / "sub"))
    assert fuzzylang.load(RULES[0]).name
    assert fuzzylang.load(RULES[0]).name

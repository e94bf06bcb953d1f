"""The on-disk cache of YAML documents: the same documents as the strict reader, without
PyYAML once a text was read, and never an error or a stale entry from the cache."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from fuzzylang import cache_file
from uucv_common import disk_cache, yaml_cache
from uucv_common.errors import YamlError
from uucv_common.strict_yaml import load_yaml

ROOT = Path(__file__).resolve().parents[2]
GAINS = ROOT / "missions" / "gains" / "paper.yaml"


@pytest.fixture
def cache(tmp_path, monkeypatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv(cache_file.ENV, str(folder))
    return folder


def _entries(folder: Path) -> list[Path]:
    return sorted(folder.glob("uucv-yaml-*.cache")) if folder.exists() else []


def test_a_text_read_again_is_the_same_document_from_one_entry(cache):
    text = GAINS.read_text(encoding="utf-8")
    first = yaml_cache.cached_load_yaml(text, "g.yaml")
    assert first == load_yaml(text, "g.yaml") and len(_entries(cache)) == 1
    second = yaml_cache.cached_load_yaml(text, "elsewhere.yaml")
    assert second == first and second is not first and len(_entries(cache)) == 1
    second["fixed_gains"]["kp_heading"] = -1.0  # the caller's own copy
    assert yaml_cache.cached_load_yaml(text, "g.yaml") == first


def test_a_fresh_interpreter_reads_a_cached_document_without_pyyaml(cache):
    script = ("import json, sys; from uucv_common.yaml_cache import cached_load_yaml; "
              f"d = cached_load_yaml(open({str(GAINS)!r}).read(), 'g'); "
              "print(json.dumps({'yaml': 'yaml' in sys.modules, 'n': len(d['fixed_gains'])}))")
    env = dict(os.environ, PYTHONPATH=str(ROOT), **{cache_file.ENV: str(cache)})
    runs = [json.loads(subprocess.run([sys.executable, "-c", script], env=env, check=True,
                                      capture_output=True, text=True).stdout)
            for _ in range(2)]
    assert runs[0] == {"yaml": True, "n": 8}  # read, and stored
    assert runs[1] == {"yaml": False, "n": 8}  # from the entry


def test_errors_always_come_from_the_reader_and_are_never_stored(cache):
    text = "a: 1\na: 2\n"
    for _ in range(2):
        with pytest.raises(YamlError, match="f.yaml"):
            yaml_cache.cached_load_yaml(text, "f.yaml")
    assert _entries(cache) == []


def test_a_corrupt_entry_means_reading_again(cache):
    text = "x: [1, 2.5, .nan, true, null, 'a']\n"
    yaml_cache.cached_load_yaml(text, "f")
    (entry,) = _entries(cache)
    data = entry.read_bytes()
    entry.write_bytes(data[:-3] + b"\x00\x00\x00")  # the digest no longer matches
    got = yaml_cache.cached_load_yaml(text, "f")
    assert got["x"][:2] == [1, 2.5] and got["x"][2] != got["x"][2] and got["x"][3:] == [
        True, None, "a"]


def test_another_text_or_another_reader_is_another_entry(cache, monkeypatch):
    yaml_cache.cached_load_yaml("a: 1\n", "f")
    yaml_cache.cached_load_yaml("a: 2\n", "f")
    assert len(_entries(cache)) == 2
    monkeypatch.setattr(yaml_cache, "reader_stamp", lambda: "an edited reader")
    assert yaml_cache.cached_load_yaml("a: 1\n", "f") == {"a": 1}
    assert len(_entries(cache)) == 3


def test_values_marshal_cannot_write_are_read_every_time(cache):
    assert yaml_cache.cached_load_yaml("when: 2001-12-14\n", "f")["when"].year == 2001
    assert _entries(cache) == []


def test_the_switch_turns_the_cache_off(tmp_path, monkeypatch):
    monkeypatch.setenv(cache_file.ENV, "off")
    assert disk_cache.cache_dir() is None
    assert yaml_cache.cached_load_yaml("a: 1\n", "f") == {"a": 1}

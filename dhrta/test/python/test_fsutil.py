"""The shared atomic write: old or new content, never a torn file, no temp left behind."""
import json
import os

import pytest

from dhrta.util.fsutil import atomic_write, atomic_write_json


class Boom(Exception):
    pass


def test_new_file_text_and_bytes(tmp_path):
    p = tmp_path / "sub" / "a.txt"
    atomic_write(str(p), "hello\n")
    assert p.read_text() == "hello\n"
    atomic_write(str(p), b"\x89PNG")
    assert p.read_bytes() == b"\x89PNG"
    assert sorted(os.listdir(p.parent)) == ["a.txt"]


def test_failed_write_keeps_old_content_and_no_temp(tmp_path, monkeypatch):
    p = tmp_path / "status.json"
    atomic_write_json(str(p), {"g1": "achieved"})

    def crash(*_a, **_k):
        raise Boom("crash between write and rename")

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(Boom):
        atomic_write_json(str(p), {"g1": "failed", "g2": "achieved"})
    assert json.loads(p.read_text()) == {"g1": "achieved"}
    assert os.listdir(tmp_path) == ["status.json"]


def test_json_is_sorted_with_newline(tmp_path):
    p = tmp_path / "x.json"
    atomic_write_json(str(p), {"b": 1, "a": 2})
    text = p.read_text()
    assert text.endswith("\n") and text.index('"a"') < text.index('"b"')

"""The digests of a result's files (drillctl.io.digest, issue #41) against hashlib on the whole
file: damage past the first read chunk, a same-size edit after the digest was remembered (a
later mtime, or a file renamed over it with the old mtime), and what a sealed run.json names."""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from drillctl.io.digest import file_sha256, mismatch, run_damage, seal_run

MIB = 1 << 20


def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def test_a_flipped_byte_past_the_first_mib_changes_the_digest(tmp_path):
    data = bytearray(os.urandom(2 * MIB + 123))
    f = tmp_path / "big.bin"
    f.write_bytes(data)
    first = os.stat(f).st_mtime_ns
    assert file_sha256(f) == _sha(data)
    recorded = {"big.bin": _sha(data)}
    assert mismatch(tmp_path, recorded, "run.json") == ""
    data[3 * MIB // 2] ^= 0x01                                     # one bit, at 1.5 MiB
    with open(f, "r+b") as fh:                                     # in place: the same inode and size
        fh.seek(3 * MIB // 2)
        fh.write(data[3 * MIB // 2:3 * MIB // 2 + 1])
    os.utime(f, ns=(first + 1_000_000, first + 1_000_000))          # a millisecond later, whatever the clock
    assert file_sha256(f) == _sha(data) != recorded["big.bin"]
    assert mismatch(tmp_path, recorded, "run.json").startswith(f"{f} was changed after drillctl wrote it")


def test_a_same_size_edit_is_not_served_the_remembered_digest(tmp_path):
    f = tmp_path / "traces.h5"
    f.write_bytes(b"a" * 1000)
    first = os.stat(f).st_mtime_ns
    assert file_sha256(f) == _sha(b"a" * 1000)
    # edited in place a millisecond later: the same size and inode, a later mtime
    f.write_bytes(b"b" * 1000)
    os.utime(f, ns=(first + 1_000_000, first + 1_000_000))
    assert file_sha256(f) == _sha(b"b" * 1000)
    # another file renamed over it, its mtime set back: the same size and mtime, another inode
    other = tmp_path / "other"
    other.write_bytes(b"c" * 1000)
    os.utime(other, ns=(first + 1_000_000, first + 1_000_000))
    os.replace(other, f)
    assert file_sha256(f) == _sha(b"c" * 1000)


def test_a_sealed_run_names_every_other_file_and_the_first_damaged_one(tmp_path):
    files = {"a.txt": b"alpha", "b.bin": b"\x00\x01" * 10, "c.png": b"png"}
    for name, data in files.items():
        (tmp_path / name).write_bytes(data)
    (tmp_path / "run.json").write_text(json.dumps({"status": "ok"}))
    (tmp_path / "sub").mkdir()                                     # not a file: not sealed
    seal_run(tmp_path)
    meta = json.loads((tmp_path / "run.json").read_text())
    assert meta == {"status": "ok", "sha256": {n: _sha(d) for n, d in sorted(files.items())}}
    assert list(meta["sha256"]) == ["a.txt", "b.bin", "c.png"] and run_damage(tmp_path) == ""
    (tmp_path / "b.bin").write_bytes(b"\x00\x02" * 10)               # the second in order
    assert run_damage(tmp_path).startswith(f"{tmp_path / 'b.bin'} was changed after drillctl wrote it (20 bytes")
    (tmp_path / "b.bin").write_bytes(files["b.bin"])
    (tmp_path / "c.png").unlink()
    assert run_damage(tmp_path) == f"{tmp_path / 'c.png'} is missing (its sha256 is in run.json)"
    assert mismatch(tmp_path, {}, "point.json") == \
        f"{tmp_path / 'point.json'} records no sha256 of its files (written by an older drillctl)"
    assert run_damage(Path(tmp_path / "sub")) == f"{tmp_path / 'sub' / 'run.json'} cannot be read"

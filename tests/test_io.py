"""armswing.io.atomic_write: a failed write leaves neither the target nor a temporary file behind."""

import pytest

from armswing.io import atomic_write


def test_atomic_write_writes_and_keeps_the_suffix(tmp_path):
    seen = []

    def write(tmp):
        seen.append(tmp.suffix)
        tmp.write_text("ok")

    out = atomic_write(tmp_path / "sub" / "table.csv", write)
    assert out.read_text() == "ok" and seen == [".csv"]
    assert sorted(p.name for p in out.parent.iterdir()) == ["table.csv"]


def test_failed_write_leaves_nothing_and_keeps_the_old_file(tmp_path):
    target = tmp_path / "numbers.json"
    target.write_text("old")

    def broken(tmp):
        tmp.write_text("half")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError, match="disk full"):
        atomic_write(target, broken)
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["numbers.json"]

"""Checkpoint files: numpy arrays travel as tensors and come back as the same arrays; v1 files load."""

import numpy as np
import pytest
import torch

from armswing.agent.checkpoint import (
    CHECKPOINT_FORMAT,
    NDARRAY_TAG,
    checkpoint_path,
    load_checkpoint,
    note_segment,
    pack_arrays,
    save_checkpoint,
)


def _state():
    rng = np.random.default_rng(0)
    return {
        "replay": {"obs": rng.normal(size=(5, 3)).astype(np.float32), "step": np.arange(5, dtype=np.int64),
                   "stats_mean": rng.normal(size=3), "size": 5, "flags": np.array([True, False])},
        "rng": {"numpy": [np.random.Generator(np.random.PCG64(1)).bit_generator.state],
                "mt": np.random.RandomState(2).get_state(legacy=False)},  # uint32 key: stays numpy
        "transposed": rng.normal(size=(3, 4)).T,  # not C-contiguous
        "strings": np.array(["a", "bc"]),  # no torch dtype: stays numpy
        "tensor": torch.arange(3.0),
        "pair": (np.zeros(2, np.float64), 7),
    }


def _assert_same(a, b):
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            _assert_same(a[k], b[k])
    elif isinstance(a, (list, tuple)):
        assert type(a) is type(b) and len(a) == len(b)
        for x, y in zip(a, b, strict=True):
            _assert_same(x, y)
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.dtype == b.dtype and a.shape == b.shape
        assert np.array_equal(a, b)
    elif isinstance(a, torch.Tensor):
        assert torch.equal(a, b)
    else:
        assert a == b


def test_arrays_come_back_with_the_same_dtype_shape_and_values(tmp_path):
    state = _state()
    save_checkpoint(tmp_path, state)
    loaded = load_checkpoint(tmp_path)
    assert loaded.pop("format") == CHECKPOINT_FORMAT
    _assert_same(state, loaded)


def test_numeric_arrays_are_stored_as_tensors():
    packed = pack_arrays(_state())
    assert isinstance(packed["replay"]["obs"][NDARRAY_TAG], torch.Tensor)
    assert isinstance(packed["transposed"][NDARRAY_TAG], torch.Tensor)
    assert isinstance(packed["strings"], np.ndarray)  # no torch dtype
    assert isinstance(packed["rng"]["mt"]["state"]["key"], np.ndarray)  # uint32


def test_a_v1_checkpoint_with_numpy_inside_still_loads(tmp_path):
    state = _state()
    tmp_path.mkdir(exist_ok=True)
    torch.save({"format": "armswing-checkpoint-v1", **state}, checkpoint_path(tmp_path))
    loaded = load_checkpoint(tmp_path)
    loaded.pop("format")
    _assert_same(state, loaded)


def test_another_format_is_refused(tmp_path):
    torch.save({"format": "something-else"}, checkpoint_path(tmp_path))
    with pytest.raises(ValueError, match="not an armswing checkpoint.*something-else"):
        load_checkpoint(tmp_path)


def test_note_segment_adds_one_only_when_the_machine_or_the_code_changes():
    a, b = {"cpu": "A"}, {"cpu": "B"}
    v1, v2 = {"sha": "111", "dirty": False}, {"sha": "222", "dirty": False}
    one = [{"from_generation": 0, "machine": a, "git_sha": "111", "git_dirty": False}]
    assert note_segment([], 0, a, v1) == one
    assert note_segment(one, 40, a, v1) == one  # resumed on the same machine, same code
    assert note_segment(one, 40, b, v1) == one + [{"from_generation": 40, "machine": b, "git_sha": "111",
                                                   "git_dirty": False}]
    assert note_segment(one, 40, a, v2)[-1] == {"from_generation": 40, "machine": a, "git_sha": "222",
                                                "git_dirty": False}
    # a checkpoint from before the record: who trained its first generations is unknown
    assert note_segment([], 120, b, v1) == [{"from_generation": 0, "machine": None, "git_sha": None, "git_dirty": None},
                                            {"from_generation": 120, "machine": b, "git_sha": "111", "git_dirty": False}]

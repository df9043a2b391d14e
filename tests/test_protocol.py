"""`armswing protocol` (issue 38): one row per protocol × run from the project's evaluation files."""

from pathlib import Path

import pytest

from armswing.analysis import protocol


def test_runs_are_paired_by_mode_and_seed_from_their_paths():
    pairs = protocol._pairs([Path("r/eval/normal/seed3/flat.parquet"), Path("x/anti_normal/seed0/relief_ladder.parquet")])
    assert set(pairs) == {("normal", 3), ("anti_normal", 0)}
    with pytest.raises(ValueError, match="allowed modes"):
        protocol._pairs([Path("results/eval/flat.parquet")])


def test_a_protocol_whose_files_name_different_runs_is_refused():
    with pytest.raises(ValueError, match="name different runs"):
        protocol.compare({"metrics": {"steady_state_skip_s": 2.0}},
                         {"p": ([Path("e/normal/seed0/flat.parquet")], [Path("s/normal/seed1/relief_ladder.parquet")])})

"""git_state records the code's commit whatever the working directory (snakemake --directory)."""

import subprocess

from armswing.provenance import SOURCE_DIR, git_state


def test_git_state_from_another_working_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # not a git repository
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=SOURCE_DIR, capture_output=True, text=True)
    state = git_state()
    if head.returncode != 0:  # an installed copy outside any checkout
        assert state == {"sha": None, "dirty": None}
    else:
        assert state["sha"] == head.stdout.strip() and len(state["sha"]) == 40
        assert isinstance(state["dirty"], bool)

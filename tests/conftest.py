import functools
import os
from pathlib import Path

import pytest
from hypothesis import settings

from sds_ompl.scene import load_scene

REPO = Path(__file__).resolve().parents[1]
SCENES = REPO / "scenes"

# Compilation on first call would trip hypothesis' per-example deadline.
settings.register_profile("sds", deadline=None, max_examples=60)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "sds"))


@pytest.fixture
def scene_dir():
    return SCENES


@pytest.fixture
def isolated_cache(tmp_path, monkeypatch):
    """A fresh, empty user cache for mesh decompositions."""
    cache = tmp_path / "cache"
    monkeypatch.setenv("SDS_OMPL_CACHE", str(cache))
    return cache


@pytest.fixture(scope="session")
def shipped_scene():
    """``shipped_scene(stem)``: a scene of ``scenes/`` by its file stem, loaded once per session (scenes are frozen
    and their geometry is built once, so the tests share them)."""
    return functools.cache(lambda stem: load_scene(SCENES / f"{stem}.yaml"))

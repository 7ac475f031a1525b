import atexit
import functools
import os
import sys
from pathlib import Path

import pytest
from hypothesis import settings

from sds_ompl.scene import load_scene

REPO = Path(__file__).resolve().parents[1]
SCENES = REPO / "scenes"

# Compilation on first call would trip hypothesis' per-example deadline.
settings.register_profile("sds", deadline=None, max_examples=60)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "sds"))


def _silence_the_teardown():
    """Send what the interpreter's teardown prints to /dev/null, once pytest has said everything it has to say.

    OMPL's bindings print "nanobind: leaked N instances!" and a list of types and functions at exit for objects
    still referenced from C++ (harmless; the command line skips the teardown for the same reason). The teardown
    still runs, with the exit status; only its lines go. An atexit handler, since pytest restores the terminal's
    file descriptors after its last hook, and atexit handlers run before the bindings' check.
    """
    sys.stdout.flush()
    sys.stderr.flush()
    quiet = os.open(os.devnull, os.O_WRONLY)
    os.dup2(quiet, 1)
    os.dup2(quiet, 2)
    os.close(quiet)


atexit.register(_silence_the_teardown)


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

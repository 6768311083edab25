"""Shared test setup: offscreen MuJoCo rendering and the paths of the checkout."""
import os
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

REPO = Path(__file__).resolve().parents[1]
LOGIC = REPO / "logic"


@pytest.fixture
def logic_dir() -> Path:
    """The stock rule base of the checkout."""
    return LOGIC

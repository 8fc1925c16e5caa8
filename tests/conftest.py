"""Shared fixtures and the hypothesis profile of CI."""

from __future__ import annotations

import os

import pytest
from hypothesis import settings

# CI runs the property tests with a fixed seed sequence, so that a run is reproducible; local
# runs explore new examples each time.
settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.fixture
def tmp_cwd(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path

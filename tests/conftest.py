"""Shared test configuration.

Tests marked ``@pytest.mark.anyio`` run once on asyncio and once on trio (anyio's
pytest plugin); tests marked ``@pytest.mark.asyncio`` run under pytest-asyncio, the
way aiobt's users run theirs.
"""

from __future__ import annotations

import pytest


@pytest.fixture(params=["asyncio", "trio"])
def anyio_backend(request: pytest.FixtureRequest) -> str:
    """Run every anyio test on both backends."""
    return str(request.param)

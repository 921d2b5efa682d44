"""The injectable clock and id source."""

from __future__ import annotations

import re
import uuid
from datetime import datetime, timezone

import pytest

from teamstudy.core import clock, ids


def test_a_virtual_clock_moves_only_when_told_and_never_back() -> None:
    virtual = clock.VirtualClock(1_000)
    with clock.use_clock(virtual):
        assert clock.now_ms() == 1_000
        assert virtual.advance(250) == 1_250 and clock.now_ms() == 1_250
        assert clock.utcnow() == datetime(1970, 1, 1, 0, 0, 1, 250_000, tzinfo=timezone.utc)
        with pytest.raises(ValueError, match="cannot go back"):
            virtual.set(1_000)
        with pytest.raises(ValueError):
            virtual.advance(-1)
    assert isinstance(clock.current_clock(), clock.SystemClock)  # restored after the block


def test_seeded_ids_repeat_with_their_seed_and_look_like_the_real_ones() -> None:
    def draw(seed: int) -> list:
        with ids.use_ids(ids.SeededIds(seed)):
            return [ids.new_uuid(), ids.new_token(24), ids.new_hex(4), ids.new_seed(48)]

    first = draw(3)
    assert first == draw(3) and first != draw(4)
    u, token, hex8, seed = first
    assert uuid.UUID(u).version == 4
    assert re.fullmatch(r"[A-Za-z0-9_-]{32}", token)  # as secrets.token_urlsafe(24)
    assert re.fullmatch(r"[0-9a-f]{8}", hex8) and 0 <= seed < 2**48
    assert isinstance(ids.new_uuid(), str) and ids.new_uuid() != ids.new_uuid()  # back to secrets

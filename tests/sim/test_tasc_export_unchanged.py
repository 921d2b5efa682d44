"""The TASC studies export exactly what they exported before the task plug-in seam (issue 9).

With the clock and the id source fixed (tests/sim/tasc_export.py), simulated participants of nav 1,
nav 2 and the tower are played through the real API and exported; every file must equal, byte for
byte, the committed export in tests/sim/tasc_export/.
"""

from __future__ import annotations

import difflib
from pathlib import Path

from tests.sim.tasc_export import files_of, make_export

FIXTURE = Path(__file__).parent / "tasc_export"


def test_the_tasc_export_is_unchanged_byte_for_byte(tmp_path: Path, cache_dir: Path) -> None:
    make_export(tmp_path / "export", cache_dir)
    fresh, fixed = files_of(tmp_path / "export"), files_of(FIXTURE)
    assert sorted(fresh) == sorted(fixed)
    for name, data in fixed.items():
        if fresh[name] != data:
            diff = difflib.unified_diff(data.decode().splitlines(), fresh[name].decode().splitlines(),
                                        "committed", "fresh", n=0, lineterm="")
            raise AssertionError(f"{name} changed:\n" + "\n".join(list(diff)[:12]))


"""Formula neutralization in the CSV export (issue 7, point 9), checked against an independent
statement of the rule: after stripping what a spreadsheet skips, a formula sign must not lead."""

from __future__ import annotations

import pytest

from teamstudy.services.export import neutralize

SIGNS = "=+-@|;"
FULL_WIDTH = "＝＋－＠｜；\ufe62\ufe63\ufe66\ufe6b\ufe54"  # and the small forms
LEADS = [" ", "  ", "\n", "\r\n", "\t", "\u00a0", "\u3000", "\ufeff", "\u200b", "\u200d", "\u2060",
         "\u200e", "\u200f", "\u202e", "\u2066", "\u061c", " \ufeff\u202e ", "\ufe0f", "\u3164", "\u2800", "\u00ad",
         "\u2061", "\u2064"]


@pytest.mark.parametrize("sign", list(SIGNS + FULL_WIDTH + "\u2212"))
@pytest.mark.parametrize("lead", ["", *LEADS])
def test_every_hidden_formula_start_gets_an_apostrophe(lead: str, sign: str) -> None:
    text = f"{lead}{sign}HYPERLINK(\"https://evil.invalid\")"
    assert neutralize(text) == "'" + text


@pytest.mark.parametrize("text", ["ok", "a=b", "1-2", "name@host", "", " plain", "\u200bword"])
def test_harmless_text_is_unchanged(text: str) -> None:
    assert neutralize(text) == text


def test_numbers_are_never_changed() -> None:
    assert [neutralize(v) for v in (-2.5, -1, 0, None)] == [-2.5, -1, 0, None]


def test_an_original_apostrophe_stays_distinguishable() -> None:
    originals = ["'quoted", "=1+1", "''two", "'=1", "plain", "\t=x", "\tlead"]
    written = [neutralize(v) for v in originals]
    assert written == ["''quoted", "'=1+1", "'''two", "''=1", "plain", "'\t=x", "'\tlead"]
    # The reader's rule: drop one leading apostrophe from a cell that has one.
    assert [w[1:] if w.startswith("'") else w for w in written] == originals
    assert len(set(written)) == len(originals)

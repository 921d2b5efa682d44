"""wide.csv's rows from hand-made sessions: means over test trials, subscales, the preference."""

from __future__ import annotations

from teamstudy.services.wide_table import WideSession, mean_of_trials, wide_columns, wide_rows

MEASURES = ["reward", "path_length", "authority"]


def test_means_over_the_condition_s_test_trials() -> None:
    trials = [{"reward": 92.0, "path_length": 8, "authority": "manual"},
              {"reward": 87.0, "path_length": 11, "authority": "manual"},
              {"reward": "", "path_length": 6, "authority": "manual"}]  # a blank reward is left out
    assert mean_of_trials(trials, "reward") == 89.5  # (92 + 87) / 2
    assert mean_of_trials(trials, "path_length") == 25 / 3  # (8 + 11 + 6) / 3
    assert mean_of_trials(trials, "authority") == "manual"
    assert mean_of_trials([{"authority": "manual"}, {"authority": "semi"}], "authority") == ""
    assert mean_of_trials([], "reward") == ""


def test_one_row_per_participant_and_condition_in_the_order_played() -> None:
    s = WideSession({"participant_id": "p1", "session_id": "s1", "study": "tasc-nav2", "cell": "legibility,value",
                     "level": "", "simulated": 1, "excluded": 0}, ["legibility", "value"])
    s.trials = {"legibility": [{"reward": 90.0, "path_length": 10, "authority": ""},
                               {"reward": 86.0, "path_length": 14, "authority": ""}],
                "value": [{"reward": 95.0, "path_length": 7, "authority": ""}]}
    s.subscales = {("legibility", "MR"): 4.0, ("legibility", "CMS"): 3.5, ("value", "MR"): 2.0}
    s.post_test = {("overall", "pref"): 11 / 3}
    s.answers = {"age": 34, "gender": 2, "gender_label": "Male", "preferred_condition": "value"}
    columns = wide_columns(MEASURES, ["CMS", "MR"], [("overall", "pref")])
    assert columns == ["participant_id", "session_id", "study", "cell", "level", "condition", "position",
                       "simulated", "excluded", "test_trials", "reward", "path_length", "authority",
                       "subscale_CMS", "subscale_MR", "post_test_overall_pref", "age", "gender", "gender_label",
                       "preferred_condition", "prefers_this"]
    rows = [dict(zip(columns, r)) for r in wide_rows([s], MEASURES, ["CMS", "MR"], [("overall", "pref")])]
    assert [(r["condition"], r["position"], r["test_trials"], r["reward"], r["path_length"], r["subscale_CMS"],
             r["subscale_MR"], r["prefers_this"]) for r in rows] == [
        ("legibility", 1, 2, 88.0, 12.0, 3.5, 4.0, 0),  # (90 + 86) / 2, (10 + 14) / 2
        ("value", 2, 1, 95.0, 7.0, "", 2.0, 1),  # no CMS answer for value: blank
    ]
    assert all(r["post_test_overall_pref"] == 11 / 3 and r["gender_label"] == "Male" for r in rows)


def test_no_preference_leaves_prefers_this_blank() -> None:
    s = WideSession({"session_id": "s2"}, ["a", "b"], answers={"preferred_condition": ""})
    rows = wide_rows([s], [], [], [])
    assert [r[-1] for r in rows] == ["", ""] and [r[6] for r in rows] == [1, 2]

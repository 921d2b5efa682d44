"""The report's plots (matplotlib, Agg), each returned as inline SVG text.

- ``bars_with_se``: a measure's mean per condition with its standard error (Tercio Figs. 7, 10-13);
- ``grid_paths``: every trial's robot and human paths over the grid, one panel per condition
  (TASC Fig. 2);
- ``meter_over_steps``: a per-step meter (the tower's exhaustion) over time steps, per condition;
- ``gantt``: one trial's activities per agent over time;
- ``likert_diverging``: each subscale's answers per condition as diverging stacked bars.
"""

from __future__ import annotations

import io
import json
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from teamstudy.analysis.plan import Descriptive  # noqa: E402
from teamstudy.tasks.analysis_spec import GanttSource  # noqa: E402

__all__ = ["bars_with_se", "gantt", "grid_paths", "likert_diverging", "meter_over_steps"]

plt.rcParams.update({"svg.fonttype": "none", "svg.hashsalt": "teamstudy", "font.size": 9,
                     "axes.spines.top": False, "axes.spines.right": False})
COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b")


def _svg(fig: Any) -> str:
    buf = io.StringIO()
    fig.savefig(buf, format="svg", bbox_inches="tight", metadata={"Date": None})
    plt.close(fig)
    text = buf.getvalue()
    return text[text.index("<svg"):]


def bars_with_se(title: str, rows: Sequence[Descriptive], labels: Mapping[str, str]) -> str:
    """A bar per condition: the mean, with its standard error as the error bar."""
    fig, ax = plt.subplots(figsize=(3.6, 2.6))
    names = [labels.get(r.condition, r.condition) for r in rows]
    ax.bar(names, [r.mean for r in rows], yerr=[0 if np.isnan(r.se) else r.se for r in rows], capsize=4,
           color=[COLORS[i % len(COLORS)] for i in range(len(rows))])
    for i, r in enumerate(rows):
        ax.annotate(f"n={r.n}", (i, 0), ha="center", va="bottom", fontsize=7, color="white")
    ax.set_title(title, fontsize=9)
    ax.set_ylabel("mean ± SE")
    return _svg(fig)


def _cell(text: Any) -> tuple[float, float] | None:
    try:
        state = json.loads(text)
        return float(state["x"]), float(state["y"])
    except (TypeError, ValueError, KeyError):
        return None


def grid_paths(steps: pd.DataFrame, params: Mapping[str, Any], conditions: Sequence[str],
               labels: Mapping[str, str]) -> str:
    """Every test trial's path, robot moves gray and human moves black, over the grid (obstacles
    dark, goals green), one panel per condition; y grows downwards as on the page."""
    width, height = int(params.get("width", 10)), int(params.get("height", 10))
    fig, axes = plt.subplots(1, len(conditions), figsize=(3.2 * len(conditions), 3.4), squeeze=False)
    rng = np.random.default_rng(0)
    for ax, condition in zip(axes[0], conditions):
        ax.set_xlim(-0.5, width - 0.5)
        ax.set_ylim(height - 0.5, -0.5)
        ax.set_xticks(range(width))
        ax.set_yticks(range(height))
        ax.grid(True, color="#ddd", linewidth=0.5)
        ax.set_aspect("equal")
        for x, y in params.get("obstacles", []):
            ax.add_patch(plt.Rectangle((x - 0.5, y - 0.5), 1, 1, color="#444"))
        for goal in params.get("goals", []):
            x, y = goal["cell"]
            ax.add_patch(plt.Rectangle((x - 0.5, y - 0.5), 1, 1, color="#5c5"))
            ax.text(x, y, goal["name"], ha="center", va="center", fontsize=8, zorder=5, fontweight="bold")
        part = steps[steps["condition"] == condition]
        groups = list(part.groupby(["session_id", "trial_index"]))
        # Fainter as trials pile up, so that the paths most trials share stand out.
        fade = min(1.0, 25 / max(1, len(groups)))
        trials = 0
        for _, trial in groups:
            trials += 1
            jitter = rng.uniform(-0.15, 0.15, 2)  # overlaid paths stay visible
            for _, step in trial.sort_values("step_index").iterrows():
                a, b = _cell(step["state_before"]), _cell(step["state_after"])
                if a is None or b is None:
                    continue
                robot = step["actor"] == "robot"
                ax.plot([a[0] + jitter[0], b[0] + jitter[0]], [a[1] + jitter[1], b[1] + jitter[1]],
                        color="#999" if robot else "#000", alpha=(0.3 if robot else 0.6) * fade, linewidth=1)
        start = params.get("start")
        if start:
            ax.plot(*start, marker="*", color="#d62728", markersize=10)
        ax.set_title(f"{labels.get(condition, condition)} ({trials} trials)", fontsize=9)
    fig.suptitle("Paths of every test trial (robot gray, human black; start: star)", fontsize=9)
    return _svg(fig)


def meter_over_steps(steps: pd.DataFrame, key: str, label: str, conditions: Sequence[str],
                     labels: Mapping[str, str]) -> str:
    """The meter ``details[key]`` after each time step: every trial thin, the mean per step thick
    (where a fifth of the trials, two at least, last that long)."""
    fig, ax = plt.subplots(figsize=(5.5, 3))
    rows = steps[steps["actor"] == "human"]
    for i, condition in enumerate(conditions):
        part = rows[rows["condition"] == condition]
        curves = []
        for _, trial in part.groupby(["session_id", "trial_index"]):
            values = [json.loads(d).get(key) if isinstance(d, str) else None for d in trial.sort_values("step_index")["details"]]
            curve = np.array([np.nan if v is None else float(v) for v in values])
            if len(curve):
                curves.append(curve)
                ax.plot(np.arange(1, len(curve) + 1), curve, color=COLORS[i], alpha=0.15, linewidth=0.8)
        if curves:
            longest = max(len(c) for c in curves)
            stack = np.full((len(curves), longest), np.nan)
            for j, c in enumerate(curves):
                stack[j, :len(c)] = c
            mean = np.nanmean(stack, axis=0)
            # The mean only where a fifth of the trials (two at least) are still running.
            mean[(~np.isnan(stack)).sum(axis=0) < max(2, len(curves) / 5)] = np.nan
            ax.plot(np.arange(1, longest + 1), mean, color=COLORS[i], linewidth=2.2,
                    label=f"{labels.get(condition, condition)} (mean of {len(curves)} trials)")
    ax.set_xlabel("time step")
    ax.set_ylabel(label)
    ax.set_title(f"{label} after each time step", fontsize=9)
    ax.legend(fontsize=7, frameon=False)
    return _svg(fig)


def gantt(activities: pd.DataFrame, source: GanttSource, title: str) -> str:
    """One trial's activities: a row per agent, a bar per activity from its begin to its end."""
    fig, ax = plt.subplots(figsize=(8, 2.6))
    agents = list(dict.fromkeys(activities[source.agent].astype(str)))
    for i, agent in enumerate(agents):
        part = activities[activities[source.agent].astype(str) == agent]
        for k, (_, row) in enumerate(part.iterrows()):
            begin = float(row[source.begin]) * source.to_seconds
            end_value = pd.to_numeric(row[source.end], errors="coerce")
            if np.isnan(end_value):
                continue
            end = float(end_value) * source.to_seconds
            ax.barh(i, end - begin, left=begin, color=COLORS[i % len(COLORS)], alpha=0.55 + 0.35 * (k % 2),
                    edgecolor="white", height=0.6)
            if end - begin > 0:
                # "build:S1:base" -> "S1 base", "fetch:pink_squares" -> "pink_squares".
                name = str(row[source.activity]).split(":")
                ax.text(begin + (end - begin) / 2, i, " ".join(name[1:]) or name[0], ha="center",
                        va="center", fontsize=5.5, clip_on=True, rotation=90 if end - begin < 12 else 0)
    ax.set_yticks(range(len(agents)))
    ax.set_yticklabels(agents)
    ax.invert_yaxis()
    ax.set_xlabel("time since the trial's start (s)")
    ax.set_title(title, fontsize=9)
    return _svg(fig)


def likert_diverging(items: pd.DataFrame, conditions: Sequence[str], labels: Mapping[str, str],
                     points: int) -> str:
    """Each subscale's raw answers per condition: the share of each answer, disagreement left of
    0 and agreement right of it, the neutral middle split across 0."""
    subscales = list(dict.fromkeys(items["subscale"].dropna().astype(str)))
    rows = [(s, c) for s in subscales for c in conditions]
    fig, ax = plt.subplots(figsize=(7, 0.32 * len(rows) + 1.2))
    cmap = plt.get_cmap("RdBu", points)
    mid = (points + 1) / 2
    for y, (subscale, condition) in enumerate(rows):
        raw = pd.to_numeric(items[(items["subscale"] == subscale) & (items["condition"] == condition)]["raw"],
                            errors="coerce").dropna()
        if raw.empty:
            continue
        shares = np.array([(raw == v).mean() for v in range(1, points + 1)]) * 100
        left = -shares[: int(np.floor(mid)) - (1 if mid % 1 == 0 else 0)].sum()
        if mid % 1 == 0:
            left -= shares[int(mid) - 1] / 2
        for v in range(points):
            ax.barh(y, shares[v], left=left, color=cmap(v), edgecolor="white", linewidth=0.3,
                    label=str(v + 1) if y == 0 else None)
            left += shares[v]
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([f"{s} · {labels.get(c, c)}" for s, c in rows], fontsize=7)
    ax.invert_yaxis()
    ax.axvline(0, color="#333", linewidth=0.8)
    ax.set_xlabel("% of answers (disagree ← | → agree)")
    ax.set_title("Questionnaire answers per subscale and condition", fontsize=9)
    ax.legend(title="answer", ncol=points, fontsize=6, title_fontsize=7, frameon=False,
              loc="upper center", bbox_to_anchor=(0.5, -0.18 if len(rows) > 6 else -0.3))
    return _svg(fig)

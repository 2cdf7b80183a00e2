"""What a rearrangement search tried, and what blocked each plan: the entries of ``PlanResult.tried``.

Each entry gives the actions before the plan and its own (``actions``), its
``result`` and ``message``; ``relaxed``: the objects it was planned without;
``clears``: the move it cleared the way for; ``blocked_by`` (a failed plan): the
objects that rejected its candidates, in the stages and in the planar checks,
with counts, most often first.
"""

from __future__ import annotations

from pushgrasp_ros.planning.result import PlanResult
from pushgrasp_ros.scene import Scene


def blocked_by(res: PlanResult) -> dict[str, int]:
    """The objects that rejected ``res``'s candidates (the stages' and the planar checks'), most often first: id -> candidates."""
    count: dict[str, int] = {}
    for src in (res.blockers, res.planar_blockers):
        for k, n in src.items():
            count[k] = count.get(k, 0) + int(n)
    return dict(sorted(count.items(), key=lambda kv: (-kv[1], kv[0])))


def ranked_blockers(res: PlanResult, goal_id: str, scene: Scene) -> list[str]:
    """Objects of ``scene`` other than ``goal_id`` that rejected ``res``'s candidates, most often first."""
    ids = {o.id for o in scene.objects} - {goal_id}
    return [k for k in blocked_by(res) if k in ids]


def entry(actions: list[str], res: PlanResult, **extra) -> dict:
    """What ``tried`` says of one plan: the actions before it and its own, its outcome and message,
    and where it failed, the objects that rejected its candidates (``blocked_by``, id: candidates)."""
    out = {"actions": actions, **extra, "result": res.outcome.value, "message": res.message}
    if not res.ok and (by := blocked_by(res)):
        out["blocked_by"] = by
    return out


def names(actions) -> list[str]:
    """``kind object`` per action."""
    return [f"{a.kind.value} {a.object_id}" for a in actions]


def summary(tried: list[dict]) -> str:
    """The first eight entries in one line, for a message."""
    parts = []
    for t in tried[:8]:
        seq = " + ".join(t["actions"]) or "the goal alone"
        if "relaxed" in t:
            seq += f" (without {', '.join(t['relaxed'])})"
        if "clears" in t:
            seq += f" (clearing the way for {t['clears']})"
        parts.append(f"{seq}: {t['result']}")
    return "; ".join(parts) + ("; ..." if len(tried) > 8 else "")

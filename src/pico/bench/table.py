"""The bench's summary: one line per (world set, strategy), and its text table."""

from __future__ import annotations

import math
import statistics
from collections import defaultdict
from collections.abc import Iterable
from typing import Any

from pico.bench.jobs import ERROR, INVALID


def summarise(rows: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """One line per (world set, strategy)."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        if row["result"] != INVALID:
            groups[(row["world_set"], row["strategy"])].append(row)
    table = []
    for (world_set, strategy), group in sorted(groups.items()):
        done = [r for r in group if r["result"] == "exited"]
        ratios = [r["sim_time_s"] / r["oracle_time_s"] for r in done if r.get("oracle_time_s")]
        clearances = [r["min_clearance_m"] for r in group if r.get("min_clearance_m") is not None]
        pose_max = [r["pose_error_max_m"] for r in group if r.get("pose_error_max_m") is not None]
        pose_median = [r["pose_error_median_m"] for r in group if r.get("pose_error_median_m") is not None]
        heading_max = [
            r["heading_error_max_deg"] for r in group if r.get("heading_error_max_deg") is not None
        ]
        table.append(
            {
                "world_set": world_set,
                "strategy": strategy,
                "runs": len(group),
                "success_rate": len(done) / len(group),
                "median_time_s": statistics.median(r["sim_time_s"] for r in done) if done else math.nan,
                "median_time_over_oracle": statistics.median(ratios) if ratios else math.nan,
                "min_clearance_m": min(clearances) if clearances else math.nan,
                "pose_error_max_m": max(pose_max) if pose_max else math.nan,
                "pose_error_median_m": statistics.median(pose_median) if pose_median else math.nan,
                "heading_error_max_deg": max(heading_max) if heading_max else math.nan,
                "collisions": sum(r["result"] == "collision" for r in group),
                "violations": sum(int(r.get("violations", 0)) for r in group),
                "errors": sum(r["result"] == ERROR for r in group),
            }
        )
    return table


def format_table(table: list[dict[str, Any]]) -> str:
    head = (
        "world set",
        "strategy",
        "runs",
        "success",
        "median s",
        "time/oracle",
        "min clear m",
        "pose err max m",
        "pose err med m",
        "head err max deg",
        "coll",
        "viol",
        "err",
    )
    lines = [head]
    for t in table:
        lines.append(
            (
                t["world_set"],
                t["strategy"],
                str(t["runs"]),
                f"{100 * t['success_rate']:.0f}%",
                f"{t['median_time_s']:.1f}",
                f"{t['median_time_over_oracle']:.2f}",
                f"{t['min_clearance_m']:.3f}",
                f"{t['pose_error_max_m']:.3f}",
                f"{t['pose_error_median_m']:.3f}",
                f"{t['heading_error_max_deg']:.2f}",
                str(t["collisions"]),
                str(t["violations"]),
                str(t["errors"]),
            )
        )
    widths = [max(len(row[i]) for row in lines) for i in range(len(head))]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)) for row in lines)

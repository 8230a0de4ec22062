"""The bench's summary: one line per (world set, strategy), and its text table."""

from __future__ import annotations

import math
import statistics
from collections import defaultdict
from collections.abc import Iterable
from typing import Any

from pico.bench.jobs import ERROR, INVALID


def summarise(rows: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """One line per (world set, strategy); where runs made more than one attempt (``--attempts``),
    one line per attempt (``strategy #N``) and one for whole runs (``strategy all``: a run is out if
    any attempt got out, in the time of all its attempts together, the mission's clock)."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        if row["result"] != INVALID:
            groups[(row["world_set"], row["strategy"])].append(row)
    table = []
    for (world_set, strategy), group in sorted(groups.items()):
        if all(r.get("attempt", 1) == 1 for r in group):
            table.append(_line(world_set, strategy, group))
            continue
        by_attempt: dict[int, list[dict[str, Any]]] = defaultdict(list)
        for r in group:
            by_attempt[r.get("attempt", 1)].append(r)
        for k, attempt_rows in sorted(by_attempt.items()):
            # An attempt's rows carry their whole job's CPU: no real-time factor of its own.
            table.append(_line(world_set, f"{strategy} #{k}", attempt_rows, whole_jobs=False))
        table.append(_line(world_set, f"{strategy} all", missions(group)))
    return table


def missions(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per run (world, seed) from its attempts' rows: out if any attempt got out, its time
    the mission's (all attempts together), the least clearance and the sums of the counts."""
    runs: dict[tuple[str, int], list[dict[str, Any]]] = defaultdict(list)
    for r in rows:
        runs[(r.get("world_spec", r["world"]), r["seed"])].append(r)
    out = []
    for attempts in runs.values():
        attempts.sort(key=lambda r: r.get("attempt", 1))
        last = attempts[-1]
        results = [r["result"] for r in attempts]
        result = (
            "exited" if "exited" in results else "collision" if "collision" in results else last["result"]
        )
        clear = [r["min_clearance_m"] for r in attempts if r.get("min_clearance_m") is not None]
        merged = dict(last)
        merged |= {
            "result": result,
            "sim_time_s": last.get("mission_time_s", sum(r.get("sim_time_s", 0.0) for r in attempts)),
            "min_clearance_m": min(clear) if clear else None,
            "violations": sum(int(r.get("violations", 0)) for r in attempts),
        }
        for key, pick in (("pose_error_max_m", max), ("heading_error_max_deg", max)):
            values = [r[key] for r in attempts if r.get(key) is not None]
            merged[key] = pick(values) if values else None
        out.append(merged)
    return out


def real_time_factors(rows: Iterable[dict[str, Any]]) -> list[float]:
    """Per job (world, seed) whose rows carry ``job_cpu_s``: its simulated time (every attempt's,
    or the mission's on a row merged by ``missions``) over the worker's CPU for the whole job."""
    sim: dict[tuple[str, int], float] = defaultdict(float)
    cpu: dict[tuple[str, int], float] = {}
    for r in rows:
        if r.get("job_cpu_s") and r.get("sim_time_s") is not None:
            key = (r.get("world_spec", r["world"]), r["seed"])
            sim[key] += r["sim_time_s"]
            cpu[key] = r["job_cpu_s"]
    return [sim[k] / cpu[k] for k in cpu]


def _line(
    world_set: str, strategy: str, group: list[dict[str, Any]], *, whole_jobs: bool = True
) -> dict[str, Any]:
    """The summary of ``group``'s rows; ``whole_jobs``: they are all of their jobs' rows."""
    factors = real_time_factors(group) if whole_jobs else []
    done = [r for r in group if r["result"] == "exited"]
    ratios = [r["sim_time_s"] / r["oracle_time_s"] for r in done if r.get("oracle_time_s")]
    clearances = [r["min_clearance_m"] for r in group if r.get("min_clearance_m") is not None]
    pose_max = [r["pose_error_max_m"] for r in group if r.get("pose_error_max_m") is not None]
    pose_median = [r["pose_error_median_m"] for r in group if r.get("pose_error_median_m") is not None]
    heading_max = [r["heading_error_max_deg"] for r in group if r.get("heading_error_max_deg") is not None]
    return {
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
        "real_time_median": statistics.median(factors) if factors else math.nan,
        "real_time_min": min(factors) if factors else math.nan,
    }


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
        "rt med x",
        "rt min x",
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
                f"{t['real_time_median']:.1f}",
                f"{t['real_time_min']:.1f}",
            )
        )
    widths = [max(len(row[i]) for row in lines) for i in range(len(head))]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)) for row in lines)

"""``pico bench``: jobs on a process pool, error rows instead of crashes, a table and JSON."""

from __future__ import annotations

import dataclasses
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import pico.bench.jobs
import sim.session
from pico.bench.machine import machine
from pico.cli import main
from sim.referee import AttemptReport

WORLDS = Path(__file__).resolve().parents[1] / "sim" / "worlds"
REPORT_FIELDS = {
    "world", "strategy", "seed", "attempt", "result", "sim_time_s", "oracle_time_s", "path_length_m",
    "min_clearance_m", "max_speed_mps", "max_turn_rate_radps", "door_requests", "door_opened", "wall_time_s",
}  # fmt: skip


def test_bench_on_two_tiny_worlds(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "reports.json"
    worlds = [str(WORLDS / "tiny_corridor.toml"), str(WORLDS / "tiny_room.toml")]
    assert (
        main(["bench", *worlds, "--seeds", "2", "--workers", "2", "--time-budget", "60", "--json", str(out)])
        == 0
    )
    rows = json.loads(out.read_text())
    assert len(rows) == 4
    for row in rows:
        assert row.keys() >= REPORT_FIELDS
        assert row["result"] in {"exited", "collision", "standstill", "timeout", "error"}
    assert sorted({(Path(r["world_spec"]).name, r["seed"]) for r in rows}) == [
        ("tiny_corridor.toml", 0), ("tiny_corridor.toml", 1), ("tiny_room.toml", 0), ("tiny_room.toml", 1),
    ]  # fmt: skip
    table = capsys.readouterr().out
    assert "tiny_corridor.toml" in table and "pledge" in table and "success" in table


def test_a_crashing_run_is_an_error_row(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    real = sim.session.simulate_spec

    def flaky(spec: str, *args: object, **kwargs: object) -> list[AttemptReport]:
        if "tiny_room" in spec:
            raise RuntimeError("simulated crash")
        return real(spec, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(sim.session, "simulate_spec", flaky)  # the forked workers inherit it
    out = tmp_path / "reports.json"
    worlds = [str(WORLDS / "tiny_room.toml"), str(WORLDS / "tiny_corridor.toml")]
    assert main(["bench", *worlds, "--workers", "1", "--time-budget", "60", "--json", str(out)]) == 0
    rows = {Path(r["world_spec"]).name: r for r in json.loads(out.read_text())}
    assert rows["tiny_room.toml"]["result"] == "error"
    assert "simulated crash" in rows["tiny_room.toml"]["error"]
    assert rows["tiny_corridor.toml"]["result"] != "error"


def test_generated_world_ranges_and_bad_arguments(capsys: pytest.CaptureFixture[str]) -> None:
    assert pico.bench.jobs.expand_worlds("gen:3-5") == ["gen:3", "gen:4", "gen:5"]
    assert main(["bench", "gen:5-3"]) == 2
    assert "gen:5-3" in capsys.readouterr().err
    assert main(["bench", "/no/such/dir/*.toml"]) == 2
    assert "no world files found" in capsys.readouterr().err


def test_an_unknown_strategy_stops_the_bench_before_any_run(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", str(WORLDS / "tiny_room.toml"), "--strategy", "pledge,dfs"]) == 2
    captured = capsys.readouterr()
    assert "unknown strategy 'dfs'" in captured.err
    assert "tiny_room" not in captured.out  # no table: nothing ran


def test_tremaux_without_scan_matching_stops_the_bench_before_any_run(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["bench", str(WORLDS / "tiny_room.toml"), "--strategy", "pledge,tremaux"]) == 2
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and "no map is built without scan matching" in captured.err
    assert "tiny_room" not in captured.out


def test_a_journal_lets_a_bench_stop_and_go_on(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    journal, first, second = tmp_path / "runs.jsonl", tmp_path / "first.json", tmp_path / "second.json"
    worlds = [str(WORLDS / "tiny_corridor.toml"), str(WORLDS / "tiny_room.toml")]
    common = ["bench", *worlds, "--workers", "1", "--time-budget", "60", "--journal", str(journal)]
    assert main([*common, "--json", str(first)]) == 0
    assert len(journal.read_text().splitlines()) == 2

    def must_not_run(*args: object, **kwargs: object) -> list[AttemptReport]:
        raise AssertionError("a run already in the journal ran again")

    monkeypatch.setattr(sim.session, "simulate_spec", must_not_run)  # the forked workers inherit it
    assert main([*common, "--json", str(second)]) == 0
    assert json.loads(second.read_text()) == json.loads(first.read_text())
    assert "2 of 2 runs already in" in capsys.readouterr().err


def test_a_journal_runs_again_what_crashed_or_was_cut_off(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    real = sim.session.simulate_spec
    calls = tmp_path / "calls"

    def counted(spec: str, *args: object, **kwargs: object) -> list[AttemptReport]:
        with calls.open("a") as f:
            f.write(Path(spec).name + "\n")
        if "tiny_room" in spec and not (tmp_path / "fixed").exists():
            raise RuntimeError("simulated crash")
        return real(spec, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(sim.session, "simulate_spec", counted)
    journal = tmp_path / "runs.jsonl"
    worlds = [str(WORLDS / "tiny_corridor.toml"), str(WORLDS / "tiny_room.toml")]
    common = ["bench", *worlds, "--workers", "1", "--time-budget", "60", "--journal", str(journal)]
    assert main(common) == 0
    # The crashed run counts as not done; a torn line (the process died mid-write) is dropped.
    (tmp_path / "fixed").touch()
    calls.unlink()
    with journal.open("a") as f:
        f.write('{"key": "torn')
    assert main(common) == 0
    assert calls.read_text().split() == ["tiny_room.toml"]
    assert "incomplete last line 3" in capsys.readouterr().err
    assert journal.read_text().endswith("\n") and len(journal.read_text().splitlines()) == 3


def test_rows_from_a_journal_made_on_another_machine_are_named(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    journal = tmp_path / "runs.jsonl"
    worlds = [str(WORLDS / "tiny_corridor.toml"), str(WORLDS / "tiny_room.toml")]
    common = ["bench", *worlds, "--workers", "1", "--time-budget", "60", "--journal", str(journal)]
    assert main(common) == 0
    lines = [json.loads(line) for line in journal.read_text().splitlines()]
    assert all(line["machine"] == machine() for line in lines)
    capsys.readouterr()
    assert main(common) == 0
    assert "made on" not in capsys.readouterr().err  # the same machine: nothing to say
    lines[0]["machine"] = {"cpu": "Elsewhere 9000", "numpy": "1.0", "blas": "OpenBLAS Prescott"}
    del lines[1]["machine"]  # a line written before the field
    journal.write_text("".join(json.dumps(line) + "\n" for line in lines))
    assert main(common) == 0
    err = capsys.readouterr().err
    assert (
        "1 of them were made on blas OpenBLAS Prescott, cpu Elsewhere 9000, numpy 1.0, not on this one" in err
    )
    assert "1 of them were made on a machine the journal does not name" in err


def test_the_machine_names_the_blas_kernel_numpy_runs() -> None:
    made_on = machine()
    assert set(made_on) == {"cpu", "numpy", "blas"} and made_on["numpy"] == np.__version__
    if sys.platform == "linux" and "openblas" in str(np.show_config(mode="dicts")).lower():
        assert made_on["blas"].startswith("OpenBLAS ") and made_on["blas"] != "OpenBLAS "


def test_a_broken_journal_line_is_named(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    journal = tmp_path / "runs.jsonl"
    journal.write_text('{"key": "a", "rows": []}\n[1, 2]\n')
    assert main(["bench", str(WORLDS / "tiny_room.toml"), "--journal", str(journal)]) == 2
    assert f"{journal}: line 2: not a journal entry" in capsys.readouterr().err


def test_a_run_a_signal_broke_off_stops_the_bench_and_is_not_journaled(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """``kill`` of a worker alone: its runtime ends the run on the signal with a report of it.

    Journaled, that report (result "error") would count as done and never run again.
    """
    real = sim.session.simulate_spec

    def signalled(spec: str, *args: object, **kwargs: object) -> list[AttemptReport]:
        reports = real(spec, *args, **kwargs)  # type: ignore[arg-type]
        if "tiny_room" not in spec:
            return reports
        return [dataclasses.replace(r, ended_because="signal: SIGTERM received") for r in reports]

    monkeypatch.setattr(sim.session, "simulate_spec", signalled)
    journal = tmp_path / "runs.jsonl"
    worlds = [str(WORLDS / "tiny_corridor.toml"), str(WORLDS / "tiny_room.toml")]
    assert main(["bench", *worlds, "--workers", "1", "--time-budget", "60", "--journal", str(journal)]) == 1
    assert "run the same command to go on" in capsys.readouterr().err
    keys = [json.loads(line)["key"] for line in journal.read_text().splitlines()]
    assert len(keys) == 1 and "tiny_corridor" in keys[0]


def test_a_worker_that_dies_is_an_error_row(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def dies(spec: str, *args: object, **kwargs: object) -> list[AttemptReport]:
        os._exit(3)  # as a worker killed by the OS would

    monkeypatch.setattr(sim.session, "simulate_spec", dies)
    out = tmp_path / "reports.json"
    assert main(["bench", str(WORLDS / "tiny_room.toml"), "--workers", "1", "--json", str(out)]) == 0
    (row,) = json.loads(out.read_text())
    assert row["result"] == "error" and "worker died" in row["error"]
    assert row["world_spec"] == str(WORLDS / "tiny_room.toml")


def test_an_unwritable_json_file_is_named_before_any_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def must_not_run(*args: object, **kwargs: object) -> list[AttemptReport]:
        raise AssertionError("ran before the output was checked")

    monkeypatch.setattr(sim.session, "simulate_spec", must_not_run)
    out = tmp_path / "no" / "such" / "dir" / "reports.json"
    assert main(["bench", str(WORLDS / "tiny_room.toml"), "--workers", "1", "--json", str(out)]) == 2
    assert f"{out}: cannot write the reports" in capsys.readouterr().err


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_stopped_bench_kills_its_workers_and_keeps_its_journal(tmp_path: Path, sig: signal.Signals) -> None:
    journal = tmp_path / "bench.jsonl"
    command = [
        sys.executable,
        "-m",
        "pico",
        "bench",
        str(WORLDS / "tiny_room.toml"),
        "--seeds",
        "20",
        "--workers",
        "2",
        "--journal",
        str(journal),
    ]
    # A session of its own: afterwards its process group must be empty (no orphaned worker).
    bench = subprocess.Popen(command, stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 60
    while not (journal.exists() and journal.read_text().count("\n") >= 1):
        assert bench.poll() is None and time.monotonic() < deadline, "the bench ended before a run finished"
        time.sleep(0.1)
    bench.send_signal(sig)
    _, err = bench.communicate(timeout=20)
    assert bench.returncode == 1
    assert "run the same command to go on" in err and "Traceback" not in err
    time.sleep(0.5)
    with pytest.raises(ProcessLookupError):
        os.killpg(bench.pid, 0)
    assert all(json.loads(line)["rows"] for line in journal.read_text().splitlines())


def test_a_journal_key_names_files_relative_to_the_working_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A journal committed with the repository must replay in a clone anywhere: its keys hold no
    absolute path, and one file spelled two ways is one key."""
    (tmp_path / "worlds").mkdir()
    (tmp_path / "worlds" / "w.toml").write_text("")
    (tmp_path / "p.toml").write_text("")
    monkeypatch.chdir(tmp_path)

    def key(world: str, config: str) -> dict[str, object]:
        job = pico.bench.jobs.Job("set", world, "pledge", 0, None, (config,), ())
        decoded: dict[str, object] = json.loads(pico.bench.jobs.job_key(job))
        return decoded

    spelled = key("worlds/w.toml", "p.toml")
    assert spelled["world"] == os.path.join("worlds", "w.toml")
    assert spelled["config_files"] == ["p.toml"]
    assert key(str(tmp_path / "worlds" / "w.toml"), "./worlds/../p.toml") == spelled
    assert key("gen:3", "p.toml")["world"] == "gen:3"


def test_runs_of_two_attempts_get_a_line_per_attempt_and_one_for_whole_runs() -> None:
    from pico.bench.table import format_table, summarise

    def row(
        world: str, attempt: int, result: str, *, t: float, mission: float, clear: float
    ) -> dict[str, object]:
        return {"world_set": "w", "world": world, "world_spec": world, "strategy": "tremaux", "seed": 0,
                "attempt": attempt, "result": result, "sim_time_s": t, "oracle_time_s": 10.0,
                "mission_time_s": mission, "min_clearance_m": clear, "violations": 0}  # fmt: skip

    rows = [
        row("a", 1, "restarted", t=100.0, mission=100.0, clear=0.2),
        row("a", 2, "exited", t=12.0, mission=112.0, clear=0.3),
        row("b", 1, "exited", t=50.0, mission=50.0, clear=0.15),
        row("c", 1, "restarted", t=80.0, mission=80.0, clear=0.25),
        row("c", 2, "timeout", t=340.0, mission=420.0, clear=0.12),
    ]
    cpu = {"a": 4.0, "b": 1.0, "c": 8.0}  # the worker's CPU for each whole job (both attempts)
    rows = [r | {"job_cpu_s": cpu[str(r["world"])]} for r in rows]
    lines = {t["strategy"]: t for t in summarise(rows)}
    assert set(lines) == {"tremaux #1", "tremaux #2", "tremaux all"}
    # A whole run's simulated time (the mission's) over its job's CPU: 28, 50 and 52.5 x real time.
    assert lines["tremaux all"]["real_time_median"] == pytest.approx(50.0)
    assert lines["tremaux all"]["real_time_min"] == pytest.approx(28.0)
    assert math.isnan(lines["tremaux #2"]["real_time_min"])  # an attempt's rows: no job of its own
    assert lines["tremaux #1"]["runs"] == 3 and lines["tremaux #1"]["success_rate"] == pytest.approx(1 / 3)
    assert lines["tremaux #2"]["median_time_over_oracle"] == pytest.approx(1.2)  # attempt 2 alone
    whole = lines["tremaux all"]
    assert whole["runs"] == 3 and whole["success_rate"] == pytest.approx(2 / 3)
    assert whole["median_time_s"] == pytest.approx(81.0)  # (112 + 50) / 2: both attempts together
    assert whole["min_clearance_m"] == pytest.approx(0.12)
    assert "tremaux all" in format_table(summarise(rows))
    one = [r | {"attempt": 1} for r in rows if r["attempt"] == 1]
    assert [t["strategy"] for t in summarise(one)] == ["tremaux"]  # single attempts: the table as before
    assert summarise(one)[0]["real_time_min"] == pytest.approx(10.0)  # c: 80 s on 8 s of CPU


def test_a_job_row_carries_the_cpu_of_that_job_alone() -> None:
    """``job_cpu_s`` is the worker's CPU over the job, not since the worker started."""
    job = pico.bench.jobs.Job("w", str(WORLDS / "tiny_corridor.toml"), "pledge", 0, 20.0, (), ())
    busy = time.process_time()
    while time.process_time() - busy < 0.5:  # CPU spent before the job, in the same process
        pass
    before = time.process_time()
    rows = pico.bench.jobs.run_job(job)
    spent = time.process_time() - before
    assert isinstance(rows, list)
    assert rows and all(0.0 < r["job_cpu_s"] <= spent + 0.01 for r in rows)
    assert rows[0]["job_cpu_s"] >= 0.5 * spent

"""Before any motion ``./pico`` checks both devices: one line naming the one that does not answer, exit 2."""

from __future__ import annotations

import re
import socket
import threading
from collections.abc import Iterator

import pytest

from pico.cli import main
from pico.robotio.answer import DeviceError, check_base


@pytest.fixture
def silent_device() -> Iterator[str]:
    """A TCP peer on 127.0.0.1 that accepts and never answers."""
    server = socket.create_server(("127.0.0.1", 0))
    accepted: list[socket.socket] = []

    def accept() -> None:
        while True:
            try:
                accepted.append(server.accept()[0])
            except OSError:
                return

    threading.Thread(target=accept, daemon=True).start()
    yield f"socket://127.0.0.1:{server.getsockname()[1]}"
    server.close()
    for conn in accepted:
        conn.close()


FAST = ["--set", "robot.answer_timeout=0.3"]


@pytest.mark.parametrize(
    ("laser", "base", "expect"),
    [
        (
            "/dev/pico-test-no-laser",
            "/dev/null",
            r"laser /dev/pico-test-no-laser: cannot open: .*No such file",
        ),
        ("nosuch://x", "/dev/null", r"laser nosuch://x: cannot open: invalid URL"),
        (
            "SILENT",
            "/dev/null",
            r"laser socket://127\.0\.0\.1:\d+: no SCIP 2\.0 answer to VV and PP within 0\.3 s",
        ),
    ],
)
def test_a_missing_bad_or_silent_laser_is_named(
    capsys: pytest.CaptureFixture[str], silent_device: str, laser: str, base: str, expect: str
) -> None:
    code = main(["--laser", silent_device if laser == "SILENT" else laser, "--base", base, *FAST])
    err = capsys.readouterr().err
    assert code == 2
    assert re.search(expect, err), err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_a_silent_base_is_named(silent_device: str) -> None:
    with pytest.raises(
        DeviceError, match=r"^base socket://127\.0\.0\.1:\d+: no odometry report within 0\.3 s$"
    ):
        check_base(silent_device, 0.3)

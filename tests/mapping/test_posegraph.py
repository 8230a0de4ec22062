"""The pose graph closes a drifted loop and refuses a loop edge that does not fit."""

from __future__ import annotations

import numpy as np

from pico.mapping.posegraph import Edges, compose, optimise, relative, wrap


def _square(side: float = 4.0, step: float = 0.5) -> np.ndarray:
    """Keyframe poses around a square, turning left at each corner."""
    poses = []
    heading = 0.0
    x = y = 0.0
    per_side = round(side / step)
    for _ in range(4):
        for _ in range(per_side):
            poses.append((x, y, heading))
            x += step * np.cos(heading)
            y += step * np.sin(heading)
        heading += np.pi / 2
    return np.array(poses)


def _drifted(truth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sequential measurements with a heading bias of 0.3 deg per edge and 3 mm noise; the chain they give."""
    meas = relative(truth[:-1], truth[1:])
    meas[:, :2] += np.random.default_rng(0).normal(0.0, 0.003, (len(meas), 2))
    meas[:, 2] += np.radians(0.3)
    chain = [truth[0]]
    for m in meas:
        chain.append(compose(chain[-1], m))
    return meas, np.array(chain)


def _edges(seq: np.ndarray, loops: list[tuple[int, int, np.ndarray]]) -> Edges:
    n = len(seq)
    seq_info = np.diag([1 / 0.01**2, 1 / 0.01**2, 1 / np.radians(0.5) ** 2])
    loop_info = np.diag([1 / 0.02**2, 1 / 0.02**2, 1 / np.radians(0.3) ** 2])
    i = [*range(n), *(a for a, _, _ in loops)]
    j = [*range(1, n + 1), *(b for _, b, _ in loops)]
    measured = np.vstack([seq, *(m[None] for _, _, m in loops)])
    info = np.stack([seq_info] * n + [loop_info] * len(loops))
    robust = np.array([False] * n + [True] * len(loops))
    return Edges(np.array(i), np.array(j), measured, info, robust)


def _error(poses: np.ndarray, truth: np.ndarray) -> float:
    return float(np.hypot(*(poses[:, :2] - truth[:, :2]).T).max())


def test_a_loop_edge_closes_a_drifted_square() -> None:
    truth = _square()
    meas, chain = _drifted(truth)
    assert _error(chain, truth) > 0.3  # the drift the graph must undo
    loop = (0, len(truth) - 1, relative(truth[0], truth[-1]))
    poses, c2 = optimise(chain, _edges(meas, [loop]), iterations=20, kernel=3.0)
    assert _error(poses, truth) < 0.03
    assert abs(wrap(np.array([poses[-1, 2] - truth[-1, 2]]))[0]) < np.radians(0.5)
    assert c2[-1] < 11.3  # the loop edge fits (chi^2, 3 dof, 99%)


def test_a_loop_edge_that_does_not_fit_is_told_and_weighs_little() -> None:
    truth = _square()
    meas, chain = _drifted(truth)
    good = (0, len(truth) - 1, relative(truth[0], truth[-1]))
    bad_pose = truth[-1] + np.array([1.2, -0.9, 0.0])  # matched into the wrong corridor
    bad = (4, len(truth) - 1, relative(truth[4], bad_pose))
    poses, c2 = optimise(chain, _edges(meas, [good, bad]), iterations=30, kernel=3.0)
    assert c2[-1] > 100.0  # the bad edge is told by its chi^2
    assert c2[-2] < 11.3
    assert _error(poses, truth) < 0.1  # and bent the map little

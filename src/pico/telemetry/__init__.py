"""Seeing what the robot saw: MCAP recordings and a live view for Foxglove, PNG renders.

Modules are imported on demand (foxglove-sdk takes ~0.1 s to import), so a
run without ``--record``, ``--live`` or ``--render`` never loads them.
"""

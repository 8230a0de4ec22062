"""Perception: the world as one laser scan shows it (segments, nodes, doors, space).

Pure functions of one scan; ``pico.perception.pipeline.perceive`` runs them all.
"""

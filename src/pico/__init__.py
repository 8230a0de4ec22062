"""pico: a maze-solving controller for the PICO holonomic robot."""

__version__ = "0.1.0"

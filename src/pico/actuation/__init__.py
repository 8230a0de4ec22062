"""Actuation: turns the task manager's intents into base commands."""

from pico.actuation.actuator import Actuator, BaseCommand

__all__ = ["Actuator", "BaseCommand"]

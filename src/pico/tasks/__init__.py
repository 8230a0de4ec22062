"""The task manager: the seed's state machine that decides, per control tick, what PICO does."""

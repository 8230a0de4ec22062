"""Where PICO is in the maze: the map -> odom correction (pure: no IO, no clock)."""

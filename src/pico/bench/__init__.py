"""``pico bench``: jobs (``jobs``), their run on a process pool (``command``), a journal, the table."""

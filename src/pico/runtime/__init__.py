"""The runtime: one asyncio loop, fixed-rate stages, latest-value channels, the watchdog.

The runtime owns time: every stage gets ``loop.time()`` and nothing else reads
a clock, so the same controller runs in real time on the robot and in virtual
time in the simulator and the tests.
"""

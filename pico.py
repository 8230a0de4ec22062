#!/usr/bin/env python3
"""Entry point of the pico executable (PyInstaller builds ./pico from this file)."""

from pico.cli import main

if __name__ == "__main__":
    raise SystemExit(main())

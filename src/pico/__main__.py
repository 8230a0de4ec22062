"""Entry point: ``python -m pico`` in the venv, and the script PyInstaller builds ./pico from."""

from pico.cli import main

raise SystemExit(main())

"""``python -m parachute``: the command line."""

from ._entry import run

run()

"""The FMU's default experiment and its drive, as the FMU crate defines them (its
``src/interface.rs``): read from ``default_experiment.json`` next to this file, which
``cargo fmu codegen`` writes and ``cargo fmu codegen --check`` keeps in step. The packaged FMU's
``<DefaultExperiment>`` carries the same start, stop, step and tolerance.

``START``, ``STOP``, ``INTERVAL`` (the communication step) in s, ``TOLERANCE``; the drive of ``U``
is a square wave of ``AMPLITUDE`` V at ``FREQUENCY`` Hz, +AMPLITUDE in the first half period.
"""

import json
from importlib import resources

_DATA = json.loads(resources.files(__package__).joinpath("default_experiment.json").read_text(encoding="utf-8"))

START = float(_DATA["start_time"])
STOP = float(_DATA["stop_time"])
INTERVAL = float(_DATA["step_size"])
TOLERANCE = float(_DATA["tolerance"])
AMPLITUDE = float(_DATA["drive"]["amplitude"])
FREQUENCY = float(_DATA["drive"]["frequency"])

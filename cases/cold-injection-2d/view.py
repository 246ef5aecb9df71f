#!/usr/bin/env pvbatch
"""Render a cold-injection-2d run (cold water into a hydraulic fracture in hot rock) with ParaView:
the deformed mesh coloured by the pore pressure, the crack grid coloured by its opening.

    xvfb-run -a pvbatch cases/cold-injection-2d/view.py OUT/cold-injection-2d.xdmf [PNG] [--color C] [--zoom F]

Options and defaults: ../crack_view.py.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from crack_view import run  # noqa: E402

run(color="pressure", zoom=3)

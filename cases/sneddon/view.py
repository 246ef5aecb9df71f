#!/usr/bin/env pvbatch
"""Render a sneddon run (a pressurized crack in an elastic plane) with ParaView: the deformed mesh
coloured by the von Mises stress, the crack grid coloured by its opening.

    xvfb-run -a pvbatch cases/sneddon/view.py OUT/sneddon.xdmf [PNG] [--color C] [--zoom F]

Options and defaults: ../crack_view.py.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from crack_view import run  # noqa: E402

run(color="von_mises", zoom=3)

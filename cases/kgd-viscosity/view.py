#!/usr/bin/env pvbatch
"""Render a kgd-viscosity run (a viscosity-dominated plane-strain hydraulic fracture) with
ParaView: the deformed mesh coloured by the pore pressure, the crack grid coloured by its
opening.

    xvfb-run -a pvbatch cases/kgd-viscosity/view.py OUT/kgd-viscosity.xdmf [PNG] [--color C] [--zoom F]

Options and defaults: ../crack_view.py.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from crack_view import run  # noqa: E402

run(color="pressure", zoom=3)

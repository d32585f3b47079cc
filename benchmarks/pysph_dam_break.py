#!/usr/bin/python3
"""PySPH's 2D dam break example (pysph.examples.dam_break_2d) at the spacing its --dx asks for,
with its front written after every step; benchmarks/peer_dam_break.py runs it in a process of
its own. Arguments are the example's (e.g. --dx 0.05 --scheme sisph --tf 1.806 -d DIR).

Three changes to the example, all so that it is the same problem at the spacing asked for:
- The example computes h = hdx dx and m = dx^2 rho at import, from its default dx = 0.03, and
  create_particles and create_scheme use those module globals even when --dx is given: at
  another spacing every particle would carry a 0.03 spacing's mass and smoothing length. They
  are set here from --dx and --hdx before the application is built.
- Its column comes from get_2d_block, int(L/dx) + 1 points over [0, L]: in particle volume a
  column L + dx wide and 2L + dx high (Z(0) = 1 + dx/L). The block's last column and row are
  dropped, so that the column is L x 2L from the wall's face, as seepsph's.
- For sisph it computes dt = 0.125 h / vref and prints it, but its last configure_solver call
  builds the solver anew without it: every sisph run steps at the Solver's default 1e-3,
  whatever the spacing. The example's dt is passed as --timestep (unless one is given).

Writes front.csv into the output folder: t and the largest fluid x at t = 0 and after each step
(a post-step callback: every step, as seepsph's case observes its front), flushed every 100
steps, so that a run that crashes leaves its front up to about then.
"""
import argparse
import os
import sys

import numpy as np

import pysph.examples.dam_break_2d as example

FRONT_FILE = "front.csv"

_example_block = example.get_2d_block


def block_without_last_column_and_row(dx, length, height, center):
    """The example's block less its points at the largest x and the largest y: L/dx x 2L/dx
    points, each dx^2 of the column."""
    x, y = _example_block(dx=dx, length=length, height=height, center=center)
    keep = (x < x.max() - 0.5 * dx) & (y < y.max() - 0.5 * dx)
    return x[keep], y[keep]


class DamBreakFront(example.DamBreak2D):
    """The example, recording its front."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.front_file = None
        self.recorded = 0

    def record_front(self, t):
        if self.front_file is None:
            self.front_file = open(os.path.join(self.output_dir, FRONT_FILE), "w")
            self.front_file.write("t,x_max\n")
        fluid = next(a for a in self.particles if a.name == "fluid")
        self.front_file.write(f"{t!r},{float(np.max(fluid.x))!r}\n")
        self.recorded += 1
        if self.recorded % 100 == 0:
            self.front_file.flush()

    def post_step(self, solver):
        # Called after the integrator's step and before the solver advances its clock.
        self.record_front(solver.t + solver.dt)


def main(argv):
    p = argparse.ArgumentParser(add_help=False)
    p.add_argument("--dx", type=float, default=example.dx)
    p.add_argument("--hdx", type=float, default=example.hdx)
    p.add_argument("--scheme", default="wcsph")
    p.add_argument("--timestep", type=float)
    known, _ = p.parse_known_args(argv)
    if known.scheme == "sisph" and known.timestep is None:
        argv = argv + ["--timestep", repr(0.125 * known.hdx * known.dx / example.vref)]
    example.dx = known.dx
    example.h = known.hdx * known.dx
    example.m = known.dx ** 2 * example.ro
    example.get_2d_block = block_without_last_column_and_row
    app = DamBreakFront()
    app.setup(argv)
    app.record_front(app.solver.t)
    app.solve()
    app.front_file.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

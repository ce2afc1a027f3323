"""``airdata demo``: the main job.

Placeholder until the estimator-node issue lands: it says what the demo will do and exits 0.
"""
from __future__ import annotations

import argparse

PLAN = """airdata demo (placeholder): the finished demo will
  1. start uav_sim's sim_node (X8, the paper's mission, wind 6 m/s from 90 deg) faster than real time,
  2. start airdata_estimator's estimator_node on the simulator's topics,
  3. print the live estimates beside the truth and the trivial baselines, then an RMSE table.
Nothing is run yet: the estimator node is not built. See README.md."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    del parser  # no options yet


def main(args: argparse.Namespace) -> int:
    del args
    print(PLAN)
    return 0

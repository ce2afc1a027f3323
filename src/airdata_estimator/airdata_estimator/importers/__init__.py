"""Importers: other log formats -> the canonical flight log (flightlog.py), one module per
source. Each module has ``DESCRIPTION`` and ``read(path, **options) -> Imported``, with
``OPTIONS`` the names of the options it takes (``airdata import``'s ``--profile`` and ``-p``);
add a source by writing its module and its row in ``IMPORTERS``. Every importer builds its
grid with resample.py."""
from __future__ import annotations

import dataclasses
import importlib

import numpy as np

IMPORTERS = {"alfa": "airdata_estimator.importers.alfa", "rosbag": "airdata_estimator.importers.rosbag",
             "px4": "airdata_estimator.importers.px4", "ardupilot": "airdata_estimator.importers.ardupilot"}


class ImportError_(ValueError):
    """Bad input to an importer (printed as one line, exit code 2)."""

    user_error = True


@dataclasses.dataclass
class Imported:
    columns: dict[str, np.ndarray]  # canonical columns (flightlog.REQUIRED) and extra ones, equal lengths
    notes: list[str]  # what was converted how, for the user


def library(module: str, pip_name: str, source: str):
    """Import the reader library of a log format, or say in one line how to install it: the
    workspace's .venv has each (requirements.txt); a plain ROS 2 install may not (package.xml does
    not declare rosbags, pyulog or pymavlink: rosdistro had no rosdep key for them, see its comment)."""
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError:
        raise ImportError_(f"reading {source} needs the Python package '{pip_name}', which is not installed "
                           f"(pip install {pip_name}; ./airdata setup installs it into .venv)") from None


def get_importer(name: str):
    try:
        return importlib.import_module(IMPORTERS[name])
    except KeyError:
        raise ImportError_(f"unknown import source '{name}' (known: {', '.join(IMPORTERS)})") from None


def air_density(value: str) -> float:
    """``-p air_density`` (kg/m^3), which turns a differential pressure into the pitot reading."""
    try:
        rho = float(value)
        if rho > 0.0:
            return rho
    except ValueError:
        pass
    raise ImportError_(f"-p air_density must be a positive number (kg/m^3), not '{value}'")


AUTOPILOT_PARAMS = {"air_density": "1.225", "pitot": "differential_pressure"}


def autopilot_params(params: dict | None, source: str, pitots: tuple[str, ...] = ("differential_pressure", "airspeed"),
                     defaults: dict[str, str] | None = None) -> tuple[dict[str, str], float]:
    """The ``-p`` of an autopilot log's importer (px4, ardupilot), checked: ``pitot``, one of
    ``pitots`` (differential_pressure: the raw pressure converted with ``air_density``; the
    others: the autopilot's own airspeed). Returns them with their defaults, and rho."""
    defaults = {**AUTOPILOT_PARAMS, **(defaults or {})}
    merged = {**defaults, **dict(params or {})}
    unknown = [k for k in merged if k not in defaults]
    if unknown:
        raise ImportError_(f"-p {unknown[0]}: not a parameter of the {source} import (known: "
                           f"{', '.join(defaults)})")
    if merged["pitot"] not in pitots:
        raise ImportError_(f"-p pitot must be {' or '.join(pitots)}, not '{merged['pitot']}'")
    return merged, air_density(merged["air_density"])

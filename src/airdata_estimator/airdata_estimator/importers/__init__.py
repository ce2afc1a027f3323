"""Importers: other log formats -> the canonical flight log (flightlog.py), one module per
source. Each module has ``DESCRIPTION`` and ``read(path, **options) -> Imported``, with
``OPTIONS`` the names of the options it takes (``airdata import``'s ``--profile`` and ``-p``);
add a source by writing its module and its row in ``IMPORTERS`` (ArduPilot's dataflash
logs are the natural next one). Every importer builds its grid with resample.py."""
from __future__ import annotations

import dataclasses
import importlib

import numpy as np

IMPORTERS = {"alfa": "airdata_estimator.importers.alfa", "rosbag": "airdata_estimator.importers.rosbag",
             "px4": "airdata_estimator.importers.px4"}


class ImportError_(ValueError):
    """Bad input to an importer (printed as one line, exit code 2)."""

    user_error = True


@dataclasses.dataclass
class Imported:
    columns: dict[str, np.ndarray]  # canonical columns (flightlog.REQUIRED) and extra ones, equal lengths
    notes: list[str]  # what was converted how, for the user


def get_importer(name: str):
    try:
        return importlib.import_module(IMPORTERS[name])
    except KeyError:
        raise ImportError_(f"unknown import source '{name}' (known: {', '.join(IMPORTERS)})") from None

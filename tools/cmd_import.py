"""``airdata import SOURCE PATH --out FLIGHT.csv``: another log format -> the canonical flight
log (one importer module per source: airdata_estimator/importers/)."""
from __future__ import annotations

import argparse
import pathlib


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from airdata_estimator.importers import IMPORTERS

    parser.add_argument("source", help=f"log format: {', '.join(IMPORTERS)}")
    parser.add_argument("path", help="the log (file or folder, as the format has it)")
    parser.add_argument("--out", required=True, help="canonical flight log to write (CSV)")


def main(args: argparse.Namespace) -> int:
    from airdata_estimator.flightlog import FlightLogError, write_columns
    from airdata_estimator.importers import get_importer

    importer = get_importer(args.source)
    out = pathlib.Path(args.out)
    if out.is_dir() or not out.parent.exists():
        raise FlightLogError(f"cannot write {out}: {'it is a directory' if out.is_dir() else 'no such folder'}")
    imported = importer.read(args.path)
    rows = write_columns(out, imported.columns)
    print(f"import {args.source}: {args.path} -> {out}: {rows} rows, columns {' '.join(imported.columns)}")
    for note in imported.notes:
        print(f"  {note}")
    return 0

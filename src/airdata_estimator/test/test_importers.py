"""importers.library: a log format's reader library that is not installed is one clear line."""
from __future__ import annotations

import sys

import pytest

from airdata_estimator.importers import ImportError_, get_importer


@pytest.mark.parametrize("source, module, pip_name, path", [
    ("px4", "pyulog", "pyulog", "flight.ulg"),
    ("ardupilot", "pymavlink", "pymavlink", "flight.bin"),
    ("rosbag", "rosbags", "rosbags", "flight_bag"),
])
def test_a_missing_reader_library_says_what_to_install(monkeypatch, tmp_path, source, module, pip_name, path):
    for name in [m for m in sys.modules if m == module or m.startswith(module + ".")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, module, None)  # import of it now fails as if not installed
    with pytest.raises(ImportError_) as err:
        get_importer(source).read(tmp_path / path)
    assert f"needs the Python package '{pip_name}'" in str(err.value)
    assert f"pip install {pip_name}" in str(err.value)

"""Repair the include paths that the ROS 2 Jazzy PyPI wheels bake into their CMake exports.

The exported targets ``share/*/cmake/*__rosidl_generator_pyExport.cmake`` of the message
wheels name the Python and NumPy include folders of the machine that built the wheels
(``/opt/python/cpXY-cpXY/...``). CMake's generate step then fails with "Imported target
... includes non-existent path" when an interface package (airdata_msgs) is built. This
rewrites those two paths to this interpreter's folders. It is idempotent: once no file
names a missing folder it changes nothing. Run it with the venv's Python.
See ../shared/notes/ros2-jazzy-from-pypi.md.
"""
import pathlib
import re
import sys
import sysconfig

import numpy


def main() -> int:
    prefix = pathlib.Path(sys.prefix)
    py_include = sysconfig.get_paths()["include"]
    np_include = numpy.get_include()
    pattern = re.compile(r'INTERFACE_INCLUDE_DIRECTORIES "([^"]*)"')
    changed = 0
    for path in sorted(prefix.glob("share/*/cmake/*__rosidl_generator_pyExport.cmake")):
        text = path.read_text()

        def repair(match: "re.Match[str]") -> str:
            fixed = []
            for entry in match.group(1).split(";"):
                if entry and not pathlib.Path(entry).exists():
                    entry = np_include if "numpy" in entry else py_include
                fixed.append(entry)
            return f'INTERFACE_INCLUDE_DIRECTORIES "{";".join(fixed)}"'

        new = pattern.sub(repair, text)
        if new != text:
            path.write_text(new)
            changed += 1
    if changed:
        print(f"fix_ros_wheels: repaired include paths in {changed} CMake export files")
    return 0


if __name__ == "__main__":
    sys.exit(main())

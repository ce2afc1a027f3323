"""The packages are standard ROS 2 packages: every library their code imports is declared in
their package.xml (so rosdep installs it on a normal ROS 2 Jazzy machine), or, where rosdistro
has no key for it, named in a package.xml comment and pinned in requirements.txt."""
from __future__ import annotations

import ast
import pathlib
import re
import sys
import xml.etree.ElementTree as ET

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
# import name -> rosdep key (rosdistro's rosdep/python.yaml)
ROSDEP_KEYS = {"numpy": "python3-numpy", "scipy": "python3-scipy", "yaml": "python3-yaml", "casadi": "casadi-pip",
               "matplotlib": "python3-matplotlib", "tqdm": "python3-tqdm"}
PIP_ONLY = {"rosbags", "pyulog", "pymavlink"}  # no rosdep key: a package.xml comment and requirements.txt


def imported_modules(package: pathlib.Path) -> set[str]:
    names = set()
    for path in (package / package.name).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names.update(alias.name.split(".")[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.add(node.module.split(".")[0])
    return names - set(sys.stdlib_module_names) - {"__future__", package.name}


@pytest.mark.parametrize("name", ["airdata_estimator", "uav_sim"])
def test_every_import_is_a_declared_dependency(name):
    package = ROOT / "src" / name
    text = (package / "package.xml").read_text()
    declared = {e.text for e in ET.fromstring(text) if e.tag in ("depend", "exec_depend")}
    requirements = (ROOT / "requirements.txt").read_text()
    for module in sorted(imported_modules(package)):
        if module in PIP_ONLY:
            assert module in text, f"{name}/package.xml: no comment naming {module}"
            assert re.search(rf"^{module}==", requirements, re.M), f"requirements.txt does not pin {module}"
        else:
            key = ROSDEP_KEYS.get(module, module)  # a ROS package: its own name
            assert key in declared, f"{name} imports {module} but its package.xml does not declare {key}"

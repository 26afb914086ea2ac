"""Sugeno rule files (MATLAB .fis): ``faultnav.fis.load(path).evaluate(inputs)`` equals
``faultnav fis eval`` (and MATLAB's evalfis) row by row."""

from __future__ import annotations

import os
from typing import Union

from . import _faultnav
from ._faultnav import FisEngine

__all__ = ["FisEngine", "load"]


def load(path: Union[str, "os.PathLike[str]"]) -> FisEngine:
    """Reads a .fis file; raises faultnav.Error naming the file, line and field on bad input."""
    return _faultnav.load_fis(os.fspath(path))

"""stiffrt: stiffness feasibility analysis (SFR, SFP, SFE), pycapacity-compatible
capacity polytopes and stiffness capability maps of a workspace.

Everything but capability_map lives in the C++ extension stiffrt._stiffrt and is
re-exported here under the names it has always had; capability_map (maps.py)
builds a pandas DataFrame from the extension's rows, on local threads or on a
Dask cluster.
"""
from . import _stiffrt
from ._stiffrt import *  # noqa: F401,F403  (every public function and class)

# The classes report (and pickle) themselves as stiffrt.X, the name users
# import them by, not the extension's private module name.
for _name in dir(_stiffrt):
    _value = getattr(_stiffrt, _name)
    if isinstance(_value, type) and getattr(_value, "__module__", "") == _stiffrt.__name__:
        _value.__module__ = __name__
del _name, _value

from .maps import capability_map  # noqa: E402  (needs the extension above)

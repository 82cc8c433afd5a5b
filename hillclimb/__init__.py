"""hillclimb — statecharts in YAML, executed by sismic, rendered, checked, and generated as C.

Built around the iRobot Create hill-climbing controller of Koschny (Leiden, 2016).
"""

from importlib.metadata import PackageNotFoundError, version

#: the distribution name (pyproject.toml): "hillclimb" on the package index is an unrelated project
DISTRIBUTION = "hillclimb-statecharts"

try:
    __version__ = version(DISTRIBUTION)
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0"

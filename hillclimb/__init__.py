"""hillclimb — statecharts in YAML, executed by sismic, rendered, checked, and generated as C.

Built around the iRobot Create hill-climbing controller of Koschny (Leiden, 2016).
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("hillclimb")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0"

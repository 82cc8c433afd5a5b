"""The C generator: jinja2 templates that emit a CyberSim-compatible controller from a chart."""

from pathlib import Path

import sim
from sim.kernel_cache import use_cache_for

# generator/controller.py and oi_stream.py define kernels that call the simulator's: their cache is named
# by the hash of both packages' sources (sim.kernel_cache)
use_cache_for(Path(sim.__file__).parent, Path(__file__).parent)

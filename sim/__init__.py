"""The shared 2.5-D simulator of the iRobot Create (worlds, physics, sensors, faults, referee, traces)."""

from pathlib import Path

from sim.kernel_cache import use_cache_for

# compiled kernels are cached by the hash of this package's sources (sim.kernel_cache: an edited callee
# can never leave a stale caller)
use_cache_for(Path(__file__).parent)

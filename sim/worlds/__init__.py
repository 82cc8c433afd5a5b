"""Built-in world files (project format, see :mod:`sim.world.format`)."""

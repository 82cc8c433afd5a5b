"""Worlds: the model (:mod:`sim.world.model`), the project's YAML format, the CyberSim importer,
random world generation, and the top-view picture."""

from sim.world.model import Box, RampFace, Solid, StartPose, World

__all__ = ["Box", "RampFace", "Solid", "StartPose", "World"]

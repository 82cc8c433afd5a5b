"""The shared 2.5-D simulator of the iRobot Create (worlds, physics, sensors, faults, referee, traces)."""

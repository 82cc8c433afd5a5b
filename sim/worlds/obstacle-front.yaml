# hillclimb world file, format hillclimb-world/1 (see sim/world/format.py)
# Units: metres for lengths and positions, degrees for angles. Frame: x, y horizontal, z up, floor z = 0.
# arena: the floor rectangle. start: robot centre and heading_deg, the direction of its forward axis,
#   counter-clockwise from +x. solids: vertical prisms from the floor up to `height` over the simple
#   polygon `footprint` (walls, blocks). boxes: centre `position`, rotation of `angle_deg` about `axis`,
#   edge lengths `size` along the box's local x, y, z; role ramp = drivable tilted board, block = obstacle.
format: hillclimb-world/1
name: obstacle-front
source: 'CyberSim: Environment - obstacle front.xml'
arena: {xmin: 2.0, ymin: 0.3, xmax: 8.0, ymax: 5.1}
start: {x: 5.0, y: 2.5, heading_deg: 90.0}
solids: []
boxes:
- name: Box_O0
  role: block
  position: [5.0, 3.0, 0.1]
  axis: [0.0, 0.0, 1.0]
  angle_deg: 0.0
  size: [2.0, 0.1, 0.2]

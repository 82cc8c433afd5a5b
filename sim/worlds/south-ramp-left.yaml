# hillclimb world file, format hillclimb-world/1 (see sim/world/format.py)
# Units: metres for lengths and positions, degrees for angles. Frame: x, y horizontal, z up, floor z = 0.
# arena: the floor rectangle. start: robot centre and heading_deg, the direction of its forward axis,
#   counter-clockwise from +x. solids: vertical prisms from the floor up to `height` over the simple
#   polygon `footprint` (walls, blocks). boxes: centre `position`, rotation of `angle_deg` about `axis`,
#   edge lengths `size` along the box's local x, y, z; role ramp = drivable tilted board, block = obstacle.
format: hillclimb-world/1
name: south-ramp-left
source: 'CyberSim: Environment - south ramp left.xml'
notes:
- 'ramp Board_O1: tilt 10.00°, top edge 0.462–0.462 m high, meets the floor 1.34 m up the board (length 4 m)'
arena: {xmin: 0.2, ymin: -1.0, xmax: 5.8, ymax: 7.0}
start: {x: 3.5, y: 2.0, heading_deg: 130.0}
solids: []
boxes:
- name: Board_O1
  role: ramp
  position: [3.0, 3.0, 0.11]
  axis: [1.0, -1.0472e-07, 1.19691e-06]
  angle_deg: 10.000405356213388
  size: [1.5, 4.0, 0.01]

# hillclimb world file, format hillclimb-world/1 (see sim/world/format.py)
# Units: metres for lengths and positions, degrees for angles. Frame: x, y horizontal, z up, floor z = 0.
# arena: the floor rectangle. start: robot centre and heading_deg, the direction of its forward axis,
#   counter-clockwise from +x. solids: vertical prisms from the floor up to `height` over the simple
#   polygon `footprint` (walls, blocks). boxes: centre `position`, rotation of `angle_deg` about `axis`,
#   edge lengths `size` along the box's local x, y, z; role ramp = drivable tilted board, block = obstacle.
format: hillclimb-world/1
name: nhc1
source: 'CyberSim: Environment - Navigation and Hill Climb 1.xml'
notes:
- 'ramp Board_O1: tilt 11.17°, top edge 0.484–0.516 m high, meets the floor 1.40 m up the board (length 4 m)'
- block Support_O2 lies on ramp Board_O1 at u = 2.32 m, v = 0.73 m (lowest corner 0.026 m above the ramp surface)
arena: {xmin: 0.0, ymin: 0.0, xmax: 6.4, ymax: 6.4}
start: {x: 2.79142, y: 0.918, heading_deg: 90.0}
solids:
- name: block-1
  height: 0.557419
  footprint:
  - [2.95544, 2.72288]
  - [3.12162, 2.60036]
  - [3.57491, 3.2152]
  - [3.40874, 3.33771]
- name: block-2
  height: 0.474839
  footprint:
  - [2.98431, 2.72724]
  - [3.11725, 2.62923]
  - [3.54604, 3.21083]
  - [3.41311, 3.30884]
- name: block-3
  height: 0.474839
  footprint:
  - [3.20603, 2.40257]
  - [3.43715, 2.71951]
  - [3.38794, 2.7554]
  - [3.46447, 2.86034]
  - [3.8093, 2.66125]
  - [4.05704, 3.09035]
  - [3.13626, 3.62197]
  - [2.88852, 3.19287]
  - [3.07067, 3.08768]
  - [3.02263, 3.02179]
  - [2.99927, 3.03882]
  - [2.76816, 2.72188]
- name: wall-1
  height: 0.309677
  footprint:
  - [0.103226, 6.29677]
  - [0.0, 6.29677]
  - [0.0, 0.103226]
  - [0.103226, 0.103226]
- name: wall-2
  height: 0.309677
  footprint:
  - [0.0, 0.0]
  - [6.4, 0.0]
  - [6.4, 0.103226]
  - [0.0, 0.103226]
- name: wall-3
  height: 0.309677
  footprint:
  - [6.4, 6.29677]
  - [6.4, 6.4]
  - [0.0, 6.4]
  - [0.0, 6.29677]
- name: wall-4
  height: 0.309677
  footprint:
  - [6.29677, 0.103226]
  - [6.4, 0.103226]
  - [6.4, 6.29677]
  - [6.29677, 6.29677]
- name: block-4
  height: 0.27871
  footprint:
  - [1.36094, 1.45181]
  - [2.32463, 0.895425]
  - [2.68437, 1.51852]
  - [1.72068, 2.0749]
- name: block-5
  height: 0.207057
  footprint:
  - [1.06885, 4.75391]
  - [1.06885, 5.17967]
  - [0.892848, 5.17967]
  - [0.892848, 4.75391]
- name: block-6
  height: 0.207057
  footprint:
  - [1.06885, 4.75391]
  - [0.980847, 4.60149]
  - [1.34957, 4.38861]
  - [1.43757, 4.54103]
- name: block-7
  height: 0.207057
  footprint:
  - [1.06885, 5.17967]
  - [1.43757, 5.39255]
  - [1.34957, 5.54497]
  - [0.980847, 5.33209]
- name: block-8
  height: 0.207057
  footprint:
  - [1.80629, 4.75391]
  - [1.43757, 4.54103]
  - [1.52557, 4.38861]
  - [1.89429, 4.60149]
- name: block-9
  height: 0.207057
  footprint:
  - [1.43757, 5.39255]
  - [1.80629, 5.17967]
  - [1.89429, 5.33209]
  - [1.52557, 5.54497]
- name: block-10
  height: 0.207057
  footprint:
  - [1.80629, 5.17967]
  - [1.80629, 4.75391]
  - [1.98229, 4.75391]
  - [1.98229, 5.17967]
- name: block-11
  height: 0.207057
  footprint:
  - [5.53019, 5.17683]
  - [4.32667, 5.17683]
  - [4.32667, 4.75107]
  - [5.53019, 4.75107]
- name: block-12
  height: 0.207057
  footprint:
  - [4.76973, 2.30422]
  - [4.59373, 2.30422]
  - [4.59373, 1.2767]
  - [6.29677, 1.2767]
  - [6.29677, 1.4527]
  - [4.76973, 1.4527]
boxes:
- name: Board_O1
  role: ramp
  position: [2.75373, 4.2755, 0.11]
  axis: [0.46276, -0.13726, -0.87579]
  angle_deg: 23.262086482311425
  size: [1.5, 4.0, 0.01]
- name: Support_O2
  role: block
  position: [2.87014, 4.53579, 0.3]
  axis: [0.89409, -0.44619, -0.0390365]
  angle_deg: 11.1772606674121
  size: [0.3, 0.3, 0.2]

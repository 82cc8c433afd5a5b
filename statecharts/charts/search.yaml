# The search machine of the thesis (Koschny 2016, section 3.2.4, Figure 3.6), as a sismic statechart.
# Dead reckoning: x, y in grid cell units relative to the start (thesis 3.1), x along the start heading,
# headings in degrees CCW from the start heading (netAngle, SPEC §3). Every move is measured as the
# difference of netDistance / netAngle since its start (d0 / a0) and angles are wrapped, so the chart is
# correct under both odometry conventions of SPEC §3 (thesis: netDistance only increases, netAngle in
# -180..180; lab: signed sums). The odometry is zero at the mission start under both.
statechart:
  name: Search
  description: >
    Find the hill (thesis 3.2): drive straight until the wall sensor or a bumper fires, mark the track
    and obstacles on the grid, turn to the least-visited direction; on a tilt, hand over to the climb machine.
  preamble: |
    DRIVE_SPEED: int = 40  # mm/s, forward speed in Drive [1, 500] (thesis 3.2.4, 4.3)
    TURN_SPEED: int = 50  # mm/s per wheel, turning in place [1, 500] (not given in the thesis)
    N_DIRECTIONS: int = 18  # directions k*360/N to choose from, 20 deg [2, 360] (thesis 3.2.2, 4.1)
    CELL_SIZE: int = 350  # mm, grid cell edge [10, 5000] (thesis 3.2.1, 4.2)
    SEARCH_DISTANCE: int = 5000  # mm, reach of one ray [0, 100000] (thesis 3.2.2)
    GRID_CELLS: int = 161  # cells per side; 8 m each way at 100 mm cells [3, 2001] (thesis 3.2.1)
    OBSTACLE_DISTANCE: int = 200  # mm from the robot centre to a detected obstacle [0, 4000] (thesis 3.2.1)
    WALL_SENSOR_ANGLE: int = -40  # deg, where the wall sensor sees a wall at WALL_THRESHOLD, seen from the centre, relative to the heading [-180, 180] (SPEC §3)
    HILL_THRESHOLD: float = 0.02  # g^2, accelX^2 + accelY^2 >= it means tilted [0.0, 1.0] (thesis 3.2.3)
    WALL_THRESHOLD: int = 500  # wallSignal at which a wall is certainly not the hill [0, 4095] (thesis 3.2.4)
    BACKUP_DISTANCE: int = 25  # mm backed up after a bump [1, 1000] (thesis 3.2.4)
    TURN_TOLERANCE: float = 1.0  # deg, a turn is done this close to its target [0.0, 45.0]
    BUMP_TURN_LIMIT: int = 90  # deg, Bump Turn gives up without a wall signal [1, 179] (addition, docs/navigation.md)
    x: float = 0.0  # cells, dead-reckoned position (thesis 3.1)
    y: float = 0.0  # cells
    d0: int = 0  # mm, netDistance at the start of the current move
    h0: float = 0.0  # deg, heading (wrapped netAngle) at the start of the current move
    a0: int = 0  # deg, netAngle at the start of the current turn
    blocked: float = 0.0  # deg, heading that was just blocked (thesis 3.2.2)
    target: float = 0.0  # deg, heading chosen on the grid (thesis 3.2.2)
    turn_sign: int = 1  # +1 turn CCW, -1 turn CW
  root state:
    name: Search Machine
    initial: Drive
    contract:
      - always: -500 <= leftWheelSpeed <= 500 and -500 <= rightWheelSpeed <= 500
    states:
      - name: Drive
        # thesis 3.2.4: "Drives forward at full speed. This is the initial state."
        on entry: |
          leftWheelSpeed = DRIVE_SPEED
          rightWheelSpeed = DRIVE_SPEED
        contract:
          - always: leftWheelSpeed == DRIVE_SPEED and rightWheelSpeed == DRIVE_SPEED
        transitions:
          # thesis 3.2.4 Drive: "to Bump Backup if one of the bump sensors has the value true"
          # (checked before the wall sensor: a bump is certain contact). 3.2.1: mark the track on leaving,
          # along the heading at the end of the move: the wheels brake after a Turn under their
          # acceleration limit and the robot turns ~2 deg further than the heading at Turn's end
          # (issue 9 item 8; docs/navigation.md).
          - target: Bump Backup
            guard: bumpLeft or bumpRight
            priority: 1
            action: |
              mark_track(x, y, wrap180(netAngle), abs(netDistance - d0))
              x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
              y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
              blocked = wrap180(netAngle)
              d0 = netDistance
              h0 = wrap180(netAngle)
          # thesis 3.2.4 Drive: "to Test for Hill if the wall sensor's Boolean variable has the value true"
          - target: Test for Hill
            guard: wall
            action: |
              mark_track(x, y, wrap180(netAngle), abs(netDistance - d0))
              x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
              y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
              d0 = netDistance
              h0 = wrap180(netAngle)
      - name: Test for Hill
        # thesis 3.2.4: "we drive forward at half speed to check whether the wall sensor will keep
        # increasing or whether the hill will be detected" (DRIVE_SPEED > 0: // equals C's /)
        on entry: |
          leftWheelSpeed = DRIVE_SPEED // 2
          rightWheelSpeed = DRIVE_SPEED // 2
        transitions:
          # thesis 3.2.4: "to the initial state of the Climb Algorithm if it detects the hill" (3.2.3).
          # Checked first: a collision at speed also reads as tilt - the thesis's 100 mm/s failure (4.3).
          - target: Climb Hill
            guard: hill_detected(accelX, accelY)
            priority: 3
            action: |
              mark_track(x, y, h0, abs(netDistance - d0))
              x = advance_x(x, h0, abs(netDistance - d0))
              y = advance_y(y, h0, abs(netDistance - d0))
          # thesis 3.2.4: "to Bump Backup if one of the bump sensors has the value true"
          - target: Bump Backup
            guard: bumpLeft or bumpRight
            priority: 2
            action: |
              mark_track(x, y, h0, abs(netDistance - d0))
              x = advance_x(x, h0, abs(netDistance - d0))
              y = advance_y(y, h0, abs(netDistance - d0))
              blocked = wrap180(netAngle)
              d0 = netDistance
              h0 = wrap180(netAngle)
          # thesis 3.2.4: "to Turn if the analog wall signal is greater or equal to ... 500";
          # the wall ahead is marked (3.2.1) and the new heading chosen on the grid (3.2.2).
          - target: Turn
            guard: wallSignal >= WALL_THRESHOLD
            priority: 1
            action: |
              mark_track(x, y, h0, abs(netDistance - d0))
              x = advance_x(x, h0, abs(netDistance - d0))
              y = advance_y(y, h0, abs(netDistance - d0))
              blocked = wrap180(netAngle)
              mark_obstacle(x, y, blocked)
              target = choose_heading(x, y, blocked)
              turn_sign = turn_direction(target, netAngle)
          # thesis 3.2.4: "to Drive if the wall sensor's value becomes false"
          - target: Drive
            guard: not wall
            action: |
              mark_track(x, y, h0, abs(netDistance - d0))
              x = advance_x(x, h0, abs(netDistance - d0))
              y = advance_y(y, h0, abs(netDistance - d0))
              d0 = netDistance
              h0 = wrap180(netAngle)
      - name: Turn
        # thesis 3.2.4: "Turns the robot. The angle to turn is calculated using the grid" (3.2.2);
        # the shorter way round (turn_sign).
        on entry: |
          leftWheelSpeed = -turn_sign * TURN_SPEED
          rightWheelSpeed = turn_sign * TURN_SPEED
        contract:
          - always: is_grid_heading(target)
          - always: turn_sign == 1 or turn_sign == -1
        transitions:
          # thesis 3.2.4 Turn: "to Drive when it has turned by the calculated angle"
          - target: Drive
            guard: wrap180(target - netAngle) * turn_sign <= TURN_TOLERANCE
            action: |
              d0 = netDistance
              h0 = wrap180(netAngle)
      - name: Bump Backup
        # thesis 3.2.4: "it will drive backwards a bit"
        on entry: |
          leftWheelSpeed = -DRIVE_SPEED
          rightWheelSpeed = -DRIVE_SPEED
        transitions:
          # thesis 3.2.4: "to Bump Turn when it has moved 25 mm"; the backward track is marked (3.2.1)
          - target: Bump Turn
            guard: abs(netDistance - d0) >= BACKUP_DISTANCE
            action: |
              mark_track(x, y, h0 + 180.0, abs(netDistance - d0))
              x = advance_x(x, h0, -abs(netDistance - d0))
              y = advance_y(y, h0, -abs(netDistance - d0))
              a0 = netAngle
      - name: Bump Turn
        # thesis 3.2.4: "Turns toward the obstacle it bumped into so the obstacle can be marked in the
        # correct location". Counter-clockwise: that sweeps the wall sensor, which looks 45 deg to the
        # front right (SPEC §3), onto the point that was bumped.
        on entry: |
          leftWheelSpeed = -TURN_SPEED
          rightWheelSpeed = TURN_SPEED
        transitions:
          # thesis 3.2.4 Bump Turn: "to Turn if the analog wall signal is greater or equal to 500";
          # the obstacle is marked where the wall sensor now sees it (heading + WALL_SENSOR_ANGLE), the
          # point the turn was made for (3.2.1 "apparent location"), not straight ahead.
          - target: Turn
            guard: wallSignal >= WALL_THRESHOLD
            priority: 1
            action: |
              mark_obstacle(x, y, wrap180(netAngle + WALL_SENSOR_ANGLE))
              target = choose_heading(x, y, blocked)
              turn_sign = turn_direction(target, netAngle)
          # Addition (docs/navigation.md): an obstacle too low for the wall sensor never gives a signal;
          # after BUMP_TURN_LIMIT degrees the obstacle is marked where the bump was.
          - target: Turn
            guard: abs(wrap180(netAngle - a0)) >= BUMP_TURN_LIMIT
            action: |
              mark_obstacle(x, y, blocked)
              target = choose_heading(x, y, blocked)
              turn_sign = turn_direction(target, netAngle)
      - name: Climb Hill
        # thesis 3.2.4: "The hill has been found. The robot will go to the next set of states" (3.3)
        type: final
        on entry: |
          leftWheelSpeed = 0
          rightWheelSpeed = 0

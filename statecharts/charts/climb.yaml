# The climb machine of the thesis (Koschny 2016, section 3.3, Figure 3.7), as a sismic statechart.
# Headings in degrees CCW from the start heading (netAngle, SPEC §3); every turn and move is measured
# as a difference since its start (a0 / d0) with wrapped angles, so both odometry conventions work.
statechart:
  name: Climb
  description: >
    Climb the hill and come back down (thesis 3.3): find the up direction from the largest accelerometer x,
    drive up until a front cliff sensor sees the top edge, turn round, drive down until the tilt is gone;
    avoid one obstacle or side cliff at a time by backing up, turning 60 deg away and driving 200 mm.
  preamble: |
    DRIVE_SPEED: int = 40  # mm/s, forward speed [1, 500] (thesis 3.3.3, 4.3)
    TURN_SPEED: int = 50  # mm/s per wheel, turning in place [1, 500] (not given in the thesis)
    HILL_THRESHOLD: float = 0.02  # g^2, accelX^2 + accelY^2 >= it means tilted [0.0, 1.0] (thesis 3.2.3)
    BACKUP_DISTANCE: int = 25  # mm backed up before an avoid turn [1, 1000] (thesis 3.3.3)
    AVOID_TURN: int = 60  # deg turned away from an obstacle [1, 179] (thesis 3.3.2)
    AVOID_DRIVE: int = 200  # mm driven after the avoid turn [1, 5000] (thesis 3.3.2)
    TURN_TOLERANCE: float = 1.0  # deg, a turn is done this close to its target [0.0, 45.0]
    SEARCH_SETTLE: float = 6.0  # deg turned before accelX counts: the wheels' start transient [0.0, 90.0] (addition, docs/navigation.md)
    SEARCH_MARGIN: float = 0.01  # g, a sweep ends when accelX fell this far below its best [0.0, 1.0] (thesis 3.3.3 "decreases"; addition: hysteresis)
    SEARCH_MAX_SWEEP: float = 400.0  # deg, a sweep ends after this much turning (every heading seen) [1.0, 3600.0] (addition)
    ACCEL_FILTER: float = 0.25  # weight of a new sample in the smoothed accelX of the search [0.01, 1.0] (addition)
    FLAT_TICKS: int = 20  # consecutive untilted samples that end Drive Down [1, 1000] (thesis 3.3.3; addition: not one sample)
    best_r_ax: float = -10.0  # g, largest accelX while searching clockwise (below any reading)
    best_r_angle: int = 0  # deg, netAngle where it was seen (thesis 3.3.1)
    best_l_ax: float = -10.0  # g, largest accelX while searching counter-clockwise
    best_l_angle: int = 0  # deg
    up_angle: float = 0.0  # deg, heading to the top (thesis 3.3.1)
    down_angle: float = 0.0  # deg, heading to the bottom: up_angle + 180
    avoid_sign: int = 1  # +1 avoid by turning CCW (obstacle on the right), -1 CW (obstacle on the left) [-1, 1]
    turn_sign: int = 1  # +1 turn CCW, -1 turn CW
    d0: int = 0  # mm, netDistance at the start of the current move
    a0: int = 0  # deg, netAngle at the start of the current turn
    ax_f: float = 0.0  # g, accelX smoothed over the last ticks (exponential, ACCEL_FILTER) in the search
    swept: float = 0.0  # deg, turned since the start of the current search sweep
    a_last: int = 0  # deg, netAngle of the previous tick of the sweep
    flat: int = 0  # consecutive untilted samples in Drive Down
  root state:
    name: Climb Machine
    initial: Search Up Right
    contract:
      - always: -500 <= leftWheelSpeed <= 500 and -500 <= rightWheelSpeed <= 500
    states:
      - name: Search Up Right
        # thesis 3.3.3: "Turns clockwise and remembers the angle at which the greatest value is detected
        # in the x variable of the accelerometer" (3.3.1). Addition (docs/navigation.md, issue 9): the
        # maximum is that of accelX smoothed over a few ticks, counted only once the wheels have turned
        # SEARCH_SETTLE degrees (their start transient reads as acceleration), and "decreases" means
        # SEARCH_MARGIN below the best - a sample-to-sample test fired at once on noise and transients.
        on entry: |
          leftWheelSpeed = TURN_SPEED
          rightWheelSpeed = -TURN_SPEED
          ax_f = accelX
          swept = 0.0
          a_last = netAngle
        transitions:
          # thesis 3.3.3: "to Search Up L if the value of the x variable decreases" (checked first; the
          # smoothed value including this sample)
          - target: Search Up Left
            guard: ax_f + ACCEL_FILTER * (accelX - ax_f) < best_r_ax - SEARCH_MARGIN or swept >= SEARCH_MAX_SWEEP
            priority: 1
            action: best_l_ax = -10.0
          # every tick: smooth accelX, count the turn, remember the greatest value (thesis 3.3.1).
          # 'not play': sismic is inner-first, so it must leave a pressed play button to the enclosing
          # pause transition (controller.yaml).
          - guard: not play
            action: |
              ax_f = ax_f + ACCEL_FILTER * (accelX - ax_f)
              swept = swept + abs(wrap180(netAngle - a_last))
              a_last = netAngle
              if swept >= SEARCH_SETTLE and ax_f > best_r_ax:
                  best_r_ax = ax_f
                  best_r_angle = netAngle
      - name: Search Up Left
        # thesis 3.3.3: "Turns counterclockwise and remembers the angle at which the greatest value is
        # detected in the x variable" (the same smoothing, settling and margin as Search Up Right)
        on entry: |
          leftWheelSpeed = -TURN_SPEED
          rightWheelSpeed = TURN_SPEED
          swept = 0.0
          a_last = netAngle
        transitions:
          # thesis 3.3.3: "to Turn Up if the value of the x variable decreases"; 3.3.1: the up direction
          # is the one of the greater of the two maxima.
          - target: Turn Up
            guard: ax_f + ACCEL_FILTER * (accelX - ax_f) < best_l_ax - SEARCH_MARGIN or swept >= SEARCH_MAX_SWEEP
            priority: 1
            action: |
              up_angle = wrap180(best_r_angle if best_r_ax >= best_l_ax else best_l_angle)
              down_angle = wrap180(up_angle + 180.0)
              turn_sign = turn_direction(up_angle, netAngle)
          - guard: not play
            action: |
              ax_f = ax_f + ACCEL_FILTER * (accelX - ax_f)
              swept = swept + abs(wrap180(netAngle - a_last))
              a_last = netAngle
              if swept >= SEARCH_SETTLE and ax_f > best_l_ax:
                  best_l_ax = ax_f
                  best_l_angle = netAngle
      - name: Turn Up
        # thesis 3.3.3: "Turns clockwise toward the top of the hill" (here: the shorter way, turn_sign)
        on entry: |
          leftWheelSpeed = -turn_sign * TURN_SPEED
          rightWheelSpeed = turn_sign * TURN_SPEED
        transitions:
          # thesis 3.3.3: "to Drive Up if it has reached the direction determined" (3.3.1)
          - target: Drive Up
            guard: wrap180(up_angle - netAngle) * turn_sign <= TURN_TOLERANCE
      - name: Drive Up
        # thesis 3.3.3: "Drives forward at full speed"
        on entry: |
          leftWheelSpeed = DRIVE_SPEED
          rightWheelSpeed = DRIVE_SPEED
        transitions:
          # thesis 3.3.3: "to Turn Down if either the front left or the front right cliff-sensor has the
          # value true ... the robot has reached the top of the hill" (checked first)
          - target: Turn Down
            guard: cliffFrontLeft or cliffFrontRight
            priority: 2
            action: turn_sign = turn_direction(down_angle, netAngle)
          # thesis 3.3.3: "to Up Avoid Backup if any of the left bump, right bump, left cliff or right
          # cliff sensors have the value true"; 3.3.3 Up Avoid Turn: away from the side it was seen on
          # (left, or both bumpers, first).
          - target: Up Avoid Backup
            guard: bumpLeft or cliffLeft
            priority: 1
            action: |
              avoid_sign = -1
              d0 = netDistance
          - target: Up Avoid Backup
            guard: bumpRight or cliffRight
            action: |
              avoid_sign = 1
              d0 = netDistance
      - name: Turn Down
        # thesis 3.3.3: "Rotates clockwise" to the direction of the bottom (here: the shorter way)
        on entry: |
          leftWheelSpeed = -turn_sign * TURN_SPEED
          rightWheelSpeed = turn_sign * TURN_SPEED
        transitions:
          # thesis 3.3.3: "to Drive Down if it has turned to the direction it needs to drive in"
          - target: Drive Down
            guard: wrap180(down_angle - netAngle) * turn_sign <= TURN_TOLERANCE
      - name: Drive Down
        # thesis 3.3.3: "Drives forward at full speed"
        on entry: |
          leftWheelSpeed = DRIVE_SPEED
          rightWheelSpeed = DRIVE_SPEED
          flat = 0
        transitions:
          # thesis 3.3.3: "to Done if the hill is no longer detected" (3.2.3 reversed; checked first).
          # Addition (docs/navigation.md): for FLAT_TICKS samples in a row - one sample passed on the
          # ramp while the wheels accelerated downhill (the specific force cancels part of the tilt).
          - target: Done
            guard: not hill_detected(accelX, accelY) and flat + 1 >= FLAT_TICKS
            priority: 3
          # count the consecutive untilted samples ('not play': leave a press to the pause, see above)
          - guard: not play and not hill_detected(accelX, accelY)
            priority: -1
            action: flat = flat + 1
          - guard: not play and flat > 0 and hill_detected(accelX, accelY)
            priority: -1
            action: flat = 0
          # thesis 3.3.3: "to Down Avoid Backup if any of the left bump, right bump, left cliff or right
          # cliff sensors have the value true"
          - target: Down Avoid Backup
            guard: bumpLeft or cliffLeft
            priority: 2
            action: |
              avoid_sign = -1
              d0 = netDistance
          - target: Down Avoid Backup
            guard: bumpRight or cliffRight
            priority: 1
            action: |
              avoid_sign = 1
              d0 = netDistance
      - name: Up Avoid Backup
        # thesis 3.3.3: "Drives backward"
        on entry: |
          leftWheelSpeed = -DRIVE_SPEED
          rightWheelSpeed = -DRIVE_SPEED
        transitions:
          # thesis 3.3.3: "to Up Avoid Turn if it has moved 25 mm"
          - target: Up Avoid Turn
            guard: abs(netDistance - d0) >= BACKUP_DISTANCE
            action: a0 = netAngle
      - name: Up Avoid Turn
        # thesis 3.3.3: "rotate clockwise if the obstacle or cliff is detected on the left of the robot and
        # counter-clockwise if it is detected on the right"
        on entry: |
          leftWheelSpeed = -avoid_sign * TURN_SPEED
          rightWheelSpeed = avoid_sign * TURN_SPEED
        transitions:
          # thesis 3.3.3: "to Up Avoid Drive if it has turned 60 deg" (3.3.2)
          - target: Up Avoid Drive
            guard: abs(wrap180(netAngle - a0)) >= AVOID_TURN
            action: d0 = netDistance
            contract:
              - before: wrap180(netAngle - a0) * avoid_sign >= AVOID_TURN
      - name: Up Avoid Drive
        # thesis 3.3.3: "Drives forward at full speed"
        on entry: |
          leftWheelSpeed = DRIVE_SPEED
          rightWheelSpeed = DRIVE_SPEED
        transitions:
          # thesis 3.3.3: "to Turn Up if it has moved 200 mm" (3.3.2)
          - target: Turn Up
            guard: abs(netDistance - d0) >= AVOID_DRIVE
            action: turn_sign = turn_direction(up_angle, netAngle)
      - name: Down Avoid Backup
        # thesis 3.3.3: "Drives backward"
        on entry: |
          leftWheelSpeed = -DRIVE_SPEED
          rightWheelSpeed = -DRIVE_SPEED
        transitions:
          # thesis 3.3.3: "to Down Avoid Turn if it has moved a set distance ... 25 mm"
          - target: Down Avoid Turn
            guard: abs(netDistance - d0) >= BACKUP_DISTANCE
            action: a0 = netAngle
      - name: Down Avoid Turn
        # thesis 3.3.3: "Rotates away from the obstacle in the same way as in state Up Avoid Turn"
        on entry: |
          leftWheelSpeed = -avoid_sign * TURN_SPEED
          rightWheelSpeed = avoid_sign * TURN_SPEED
        transitions:
          # thesis 3.3.3: "to Down Avoid Drive if it has turned 60 deg"
          - target: Down Avoid Drive
            guard: abs(wrap180(netAngle - a0)) >= AVOID_TURN
            action: d0 = netDistance
            contract:
              - before: wrap180(netAngle - a0) * avoid_sign >= AVOID_TURN
      - name: Down Avoid Drive
        # thesis 3.3.3: "Drives forward at full speed"
        on entry: |
          leftWheelSpeed = DRIVE_SPEED
          rightWheelSpeed = DRIVE_SPEED
        transitions:
          # thesis 3.3.3: "to Turn Down if it has moved 200 mm"
          - target: Turn Down
            guard: abs(netDistance - d0) >= AVOID_DRIVE
            action: turn_sign = turn_direction(down_angle, netAngle)
      - name: Done
        # thesis 3.3.3: "This is the final state ... In this state the robot will stop moving."
        type: final
        on entry: |
          leftWheelSpeed = 0
          rightWheelSpeed = 0

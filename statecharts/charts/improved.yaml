# A second complete controller (issue 11): the lab template's play/pause (as controller.yaml) around an
# improved search and an improved climb. It keeps the thesis's machines where they work (the grid, the
# least-visited heading choice of 3.2.2, Bump Backup/Bump Turn, the avoid manoeuvres of 3.3.2) and changes
# them where the traces of docs/improved.md show them fail. Every change has a switch or a parameter whose
# thesis value turns it off, so each is measured with and without it (README "A better controller"):
#   SEARCH_SPEED / TURN_SPEED  search faster (thesis 40/50 mm/s): the thesis wandered for tens of minutes.
#   HILL_TICKS     a hill is a tilt that lasts HILL_TICKS samples with no bumper (thesis: 1 sample, so a
#                  collision's deceleration read as a hill, 4.3); checked in Drive too, not only in Test
#                  for Hill (a ramp met at an angle the wall sensor does not see).
#   AIM            the uphill direction from the accelerometer: on a plane the gravity projection
#                  (accelX, accelY) points up the fall line, so up = heading + atan2(accelY, accelX)
#                  (SPEC §3; thesis 3.3.1 searched for the largest accelX by turning). AIM=false keeps
#                  the heading the robot arrived with (the thesis sweep's typical outcome, issue 9 item 1).
#   REALIGN        re-aim while driving up and down whenever the smoothed fall-line error exceeds
#                  ALIGN_TOL (the thesis drove blind after one Turn Up: zig-zags along side edges).
#   SIDE_STEP      a side cliff on the ramp is a side edge: a small step away (EDGE_TURN, EDGE_DRIVE),
#                  not the 60 deg / 200 mm obstacle manoeuvre that drove off the other side (thesis 4.1).
#   AVOID_CLIFFS   the avoid drive watches the cliff sensors (thesis: only the drive states did) and an
#                  edge met while avoiding sends later avoidances the other way.
#   TURN_COARSE    Turn Down and the detour's Up Avoid Turn can turn fast (DOWN_TURN_FAST, AVOID_TURN_FAST)
#                  until TURN_COARSE deg are left, then finish slowly; STOP_TICKS at rest before Drive Down,
#                  which runs at DOWN_SPEED. The sixth round's option (README): 11 s faster per mission, not
#                  the default - on fresh worlds it lost more missions than it won (5 / 11, not significant).
#   DECOY_DOWN     off a remembered dead end's foot (a lasting tilt there) down its fall line until level,
#                  not DECOY_BACKUP mm blind backwards, which backed up the board and off it (seventh round).
#                  Option DECOY_EDGE (README): the turn backs up a little when the forward-moving wheel's cliff
#                  sensor fires - 7 / 0 design worlds, 0 / 2 fresh ones, so not the default.
#   BLIND_FOLLOW   an option (ninth round, README): a bump the wall sensor never sees while Bump Turn turns
#                  (an obstacle below the sensor: mostly a ramp board's low side, its foot a few decimetres
#                  on) is followed, veering toward it - 5 % faster on the design worlds, but on fresh ones it
#                  lost 10 missions and won 5, so not the default (the rule declared with them).
# Headings in degrees CCW from the start heading (netAngle, SPEC §3); moves and turns are differences
# since their start (d0 / a0), so both odometry conventions work (as search.yaml and climb.yaml).
statechart:
  name: Improved hill climbing controller
  description: >
    Play/pause with deep history around a faster grid search with a time-course hill test, then a climb
    that aims up the fall line from the accelerometer, keeps aligned, steps away from side edges and
    comes back down along the fall line.
  preamble: |
    SEARCH_SPEED: int = 265  # mm/s, forward speed of the search's Drive [1, 500] (thesis 3.2.4: DRIVE_SPEED 40; 350 before the fourth round's tune)
    CLIMB_SPEED: int = 150  # mm/s, forward speed on the ramp, up and down [1, 500] (thesis 3.3.3: DRIVE_SPEED 40; above 100 it needs TOP_BACKUP)
    TURN_SPEED: int = 150  # mm/s per wheel, turning in place in the search [1, 500] (thesis charts: 50)
    CLIMB_TURN_SPEED: int = 50  # mm/s per wheel, turning on the ramp: slow, the wheels' 0.5 m/s2 braking overshoots a 150 mm/s turn by ~10 deg [1, 500]
    DOWN_TURN_FAST: int = 50  # mm/s per wheel, Turn Down until TURN_COARSE deg are left (50 = CLIMB_TURN_SPEED: one speed; the sixth round's option: 100) [1, 500]
    AVOID_TURN_FAST: int = 50  # mm/s per wheel, Up Avoid Turn likewise (sixth round's option: 150) [1, 500]
    DOWN_SPEED: int = 150  # mm/s, Drive Down (sixth round's option: 250, with STOP_TICKS; 350 needs DOWN_SETTLE over its 0.7 s start) [1, 500]
    STOP_TICKS: int = 0  # ticks at rest between Turn Down and Drive Down (0: drive at once; sixth round's option: 10) [0, 1000]
    TURN_COARSE: float = 20.0  # deg left of Turn Down / Up Avoid Turn at which the turn slows to CLIMB_TURN_SPEED [0.0, 180.0] (sixth round)
    N_DIRECTIONS: int = 18  # directions k*360/N to choose from [2, 360] (thesis 3.2.2, 4.1)
    RAY_MIN_FREE: int = 0  # cells a ray must run before an obstacle to be scored by the mean visits of its free cells, shorter rays last (0: thesis Figure 3.5, an obstacle costs the highest count per missing cell) [0, 1000] (eighth round)
    CELL_SIZE: int = 350  # mm, grid cell edge [10, 5000] (thesis 3.2.1, 4.2)
    SEARCH_DISTANCE: int = 5300  # mm, reach of one ray [0, 100000] (thesis 3.2.2; 5000 before the fourth round's tune)
    GRID_CELLS: int = 161  # cells per side [3, 2001] (thesis 3.2.1)
    OBSTACLE_DISTANCE: int = 200  # mm from the robot centre to a detected obstacle [0, 4000] (thesis 3.2.1)
    WALL_SENSOR_ANGLE: int = -40  # deg, where the wall sensor sees a wall, relative to the heading [-180, 180] (SPEC §3)
    HILL_THRESHOLD: float = 0.02  # g^2, accelX^2 + accelY^2 >= it means tilted [0.0, 1.0] (thesis 3.2.3)
    HILL_TICKS: int = 8  # consecutive tilted samples without a bump that make a hill [1, 1000] (thesis: 1)
    WALL_THRESHOLD: int = 500  # wallSignal at which a wall is certainly not the hill [0, 4095] (thesis 3.2.4)
    BACKUP_DISTANCE: int = 25  # mm backed up after a bump [1, 1000] (thesis 3.2.4, 3.3.3)
    REBUMP_BACKUP: int = 100  # mm more backed up per bump that follows a drive of under 50 mm (0: thesis) [0, 1000]
    TURN_TOLERANCE: float = 3.0  # deg, a turn is done this close to its target [0.0, 45.0]
    BUMP_TURN_LIMIT: int = 90  # deg, Bump Turn gives up without a wall signal [1, 179] (docs/navigation.md)
    AIM: bool = True  # up direction from atan2(accelY, accelX) (false: keep the arrival heading)
    AIM_SETTLE: int = 30  # ticks standing still before the tilt is averaged (the stop's deceleration) [0, 1000]
    AIM_TICKS: int = 20  # ticks averaged for the up direction [1, 1000]
    REALIGN: bool = True  # re-aim while driving on the ramp
    ALIGN_TOL: float = 8.0  # deg of smoothed fall-line error that trigger a re-aim [0.0, 180.0]
    ALIGN_SETTLE: int = 20  # ticks after a drive starts before its error counts (wheel start transient) [0, 1000]
    ACCEL_FILTER: float = 0.2  # weight of a new sample in the smoothed accelerometer [0.01, 1.0]
    SIDE_STEP: bool = True  # a side cliff on the ramp is a side edge: small step away
    EDGE_TURN: int = 35  # deg turned away from a side edge [1, 179]
    EDGE_DRIVE: int = 80  # mm driven away from a side edge [1, 5000]
    AVOID_TURN: int = 30  # deg turned away from an obstacle [1, 179] (thesis 3.3.2: 60; third round: 30, a detour moves the robot 10 cm sideways, not 17 cm)
    AVOID_DRIVE: int = 200  # mm driven after the avoid turn [1, 5000] (thesis 3.3.2)
    AVOID_CLIFFS: bool = True  # the avoid drive watches the cliff sensors
    AVOID_FAN: bool = True  # a bump in an avoid drive (no edge met yet) turns AVOID_TURN further, the other way: headings -1, +1, -2, +2, -3 AVOID_TURN round the blocked one (false: the fourth round) (fifth round)
    AVOID_FAN_MAX: int = 150  # deg, the largest fan turn: with AVOID_TURN 30 the fan reaches 90 deg off the blocked heading (90: 60 deg, fewer climbs passed) [1, 170]
    AVOID_EDGES: bool = True  # a cliff sensor read while backing up or turning in a detour sets the side to avoid by, as one met in the avoid drive does (false: the fourth round) (fifth round)
    AVOID_GIVE_UP: bool = True  # GIVE_UP counts bumps in the avoid drive too (false: only in Drive Up, the fourth round) (fifth round)
    WALL_FOLLOW: bool = True  # a wall met after FOLLOW_EVERY grid turns is followed on the right for FOLLOW_DISTANCE (thesis: always turn)
    FOLLOW_DISTANCE: int = 9500  # mm followed along a wall before the grid chooses again [1, 100000] (8000 before the fourth round's tune)
    FOLLOW_SPEED: int = 275  # mm/s, outer wheel while following [1, 500] (250 before the fourth round's tune)
    FOLLOW_INNER: int = 100  # mm/s, inner wheel while veering toward or away from the wall [-500, 500]
    FOLLOW_NEAR: int = 600  # wallSignal above which the follower veers away [0, 4095]
    FOLLOW_FAR: int = 250  # wallSignal below which the follower veers toward the wall [0, 4095]
    FOLLOW_EVERY: int = 1  # grid turns (straight legs chosen on the grid) between two wall follows (1: after a follow, the next wall met is followed again) [1, 1000]
    BLIND_FOLLOW: bool = False  # a bump the wall sensor never sees in Bump Turn's turn (BUMP_TURN_LIMIT without a wall signal: an obstacle below the sensor, mostly a ramp board's low side) is followed too, veering toward it (false: the eighth round; true: the ninth round's option - design 15 554 / 15 553 of 16 000, 5 % faster; fresh 387 / 392 of 400, so not the default)
    BUMP_FOLLOW: bool = True  # an obstacle bumped in the search is followed too, once Bump Turn has it on the right (false: the third round) (fourth round)
    FOLLOW_CLOSE: float = 2.0  # cells: a follow back this close to where it began, after FOLLOW_LOOP_MIN mm, has gone once round an obstacle and ends (0: never, the third round) [0.0, 100.0] (fourth round; 2.0 from its tune)
    FOLLOW_LOOP_MIN: int = 2000  # mm followed before a return to the start counts as a closed loop [0, 100000]
    FOLLOW_MARK: bool = True  # mark the grid cell by cell along the wall-following track (false: the grid learns only the bumps there)
    FOLLOW_BUMP_TURN: int = 45  # deg turned CCW after a bump while following [1, 179]
    FLAT_TICKS: int = 20  # consecutive untilted samples that end Drive Down [1, 1000] (climb.yaml)
    AVOID_GROW: int = 0  # mm added to the avoid drive for each avoidance that follows another within AVOID_CLEAR, which also keeps the side (0: thesis) [0, 1000]
    AVOID_CLEAR: int = 300  # mm of Drive Up / Drive Down without a bump that end a detour [1, 5000]
    GIVE_UP: int = 30  # bumps on the way up, with no AVOID_CLEAR of clear Drive Up between, after which the ramp is a dead end: back down, remember its foot, search on (0: never, thesis; 20 before the third round) [0, 1000]
    DECOY_RADIUS: float = 4.0  # cells: a tilt this close to a remembered dead end's foot is a wall, not a hill [0.0, 100.0]
    SEARCH_CLIFFS: bool = True  # a cliff sensor in the search is an obstacle, as a bump (false: thesis, the search reacts to bumps and the wall sensor only)
    DECOY_DOWN: bool = True  # off a remembered dead end's foot downhill - stand, measure the tilt, turn down the fall line, drive until level - instead of DECOY_BACKUP mm blind backwards (false: the sixth round) (seventh round)
    DECOY_EDGE: int = 0  # back-ups of DECOY_EDGE_BACK mm a Decoy Turn may make when the side cliff sensor of its forward-moving wheel fires (0: none; 3: the option - design 7 worlds won / 0 lost, fresh 0 / 2, so not the default) [0, 100]
    DECOY_EDGE_BACK: int = 50  # mm [1, 1000]
    DECOY_BACKUP: int = 300  # mm backed away from a remembered dead end's foot [1, 5000]
    TILT_HOLD: bool = True  # no wall-signal turn while tilted samples are being counted (false: turn at once, thesis)
    STALL_TICKS: int = 200  # ticks of a back-up without odometry change that end it (0: thesis, back up until the distance) [0, 1000]
    TOP_BACKUP: int = 40  # mm backed up from the top edge before Turn Down (0: turn at once, thesis 3.3.3) [0, 1000]
    DOWN_SETTLE: int = 40  # ticks of Drive Down before the tilt may end it (the wheels' start) [0, 1000]
    x: float = 0.0  # cells, dead-reckoned position (thesis 3.1)
    y: float = 0.0  # cells
    d0: int = 0  # mm, netDistance at the start of the current move
    h0: float = 0.0  # deg, heading at the start of the current move
    a0: int = 0  # deg, netAngle at the start of the current turn
    blocked: float = 0.0  # deg, heading that was just blocked (thesis 3.2.2)
    target: float = 0.0  # deg, heading chosen on the grid (thesis 3.2.2)
    turn_sign: int = 1  # +1 turn CCW, -1 turn CW
    tilt: int = 0  # consecutive tilted samples in the search
    n: int = 0  # ticks in the current aim or ramp drive
    sx: float = 0.0  # g, summed accelX while aiming
    sy: float = 0.0  # g, summed accelY while aiming
    ax_f: float = 0.0  # g, smoothed accelX on the ramp
    ay_f: float = 0.0  # g, smoothed accelY on the ramp
    up_angle: float = 0.0  # deg, heading up the fall line
    down_angle: float = 0.0  # deg, heading down the fall line
    avoid_sign: int = 1  # +1 avoid by turning CCW (obstacle or edge on the right), -1 CW [-1, 1]
    avoid_turn: int = 30  # deg of the current avoid turn
    avoid_drive: int = 200  # mm of the current avoid drive
    prefer: int = 0  # avoid direction learnt from an edge met while avoiding (0: none yet)
    flat: int = 0  # consecutive untilted samples in Drive Down
    rebump: int = 0  # bumps in a row after drives of under 50 mm (pinned in a corner)
    backup: int = 25  # mm of the current Bump Backup
    f0: int = 0  # mm, netDistance where the current wall follow began
    follow_next: bool = False  # the next wall is followed (set after FOLLOW_EVERY grid turns)
    grid_turns: int = 0  # grid turns since the last wall follow began
    esc: int = 0  # avoidances in a row without AVOID_CLEAR of clear driving between (at most 5)
    climb_bumps: int = 0  # bumps on the way up since the last AVOID_CLEAR of clear Drive Up
    retreat: bool = False  # the current descent leaves a dead end (back to the search, not Done)
    decoys: int = 0  # dead ends remembered so far (the last two are kept)
    dx1: float = 0.0  # cells, foot of the first remembered dead end (odd decoys)
    dy1: float = 0.0  # cells
    dx2: float = 0.0  # cells, foot of the second remembered dead end (even decoys)
    dy2: float = 0.0  # cells
    off_foot: bool = False  # the current Bump Backup leaves a remembered dead end's foot (DECOY_DOWN)
    dn_h: float = 0.0  # deg, the downhill heading off a dead end's foot (DECOY_DOWN)
    dedge: int = 0  # edge back-ups of the current Decoy Turn (DECOY_EDGE)
    stall: int = 0  # ticks of the current back-up without a change of netDistance
    last_d: int = 0  # mm, netDistance at the last tick of the current back-up
    fx: float = 0.0  # cells, where the current wall follow began (FOLLOW_CLOSE)
    fy: float = 0.0  # cells
    px: float = 0.0  # cells, position of the last grid cell marked while following a wall
    py: float = 0.0  # cells
  root state:
    name: Controller
    initial: Paused
    contract:
      - always: -500 <= leftWheelSpeed <= 500 and -500 <= rightWheelSpeed <= 500
    states:
      - name: Paused
        # lab template: the robot starts paused and stands still while paused (as controller.yaml)
        initial: Paused Ready
        on entry: |
          leftWheelSpeed = 0
          rightWheelSpeed = 0
        contract:
          - always: leftWheelSpeed == 0 and rightWheelSpeed == 0
        states:
          - name: Paused Held
            transitions:
              - target: Paused Ready
                guard: not play
          - name: Paused Ready
            transitions:
              - target: Resuming
                guard: play
      - name: Resuming
        on entry: |
          leftWheelSpeed = 0
          rightWheelSpeed = 0
        transitions:
          - target: Run History
            guard: not play
      - name: Run
        initial: Search
        transitions:
          # a press pauses (inner-first, as controller.yaml)
          - target: Paused Held
            guard: play
        states:
          - name: Run History
            type: deep history
            memory: Search
          - name: Search
            initial: Drive
            transitions:
              - target: Climb
                guard: active('Climb Hill')
            states:
              - name: Drive
                # thesis 3.2.4 Drive, at SEARCH_SPEED
                on entry: |
                  leftWheelSpeed = SEARCH_SPEED
                  rightWheelSpeed = SEARCH_SPEED
                transitions:
                  # a bump is certain contact (thesis 3.2.4; checked first)
                  - target: Bump Backup
                    guard: bumpLeft or bumpRight or (SEARCH_CLIFFS and (cliffLeft or cliffFrontLeft or cliffFrontRight or cliffRight))
                    priority: 3
                    action: |
                      if abs(netDistance - d0) < 50:
                          rebump = min(rebump + 1, 4)
                      else:
                          rebump = 0
                      backup = BACKUP_DISTANCE + REBUMP_BACKUP * rebump
                      mark_track(x, y, wrap180(netAngle), abs(netDistance - d0))
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      blocked = wrap180(netAngle)
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                      tilt = 0
                  # change HILL_TICKS: a tilt that lasts, seen while driving (a collision lasts 2 ticks)
                  - target: Climb Hill
                    guard: hill_detected(accelX, accelY) and tilt + 1 >= HILL_TICKS and not ((decoys > 0 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) <= DECOY_RADIUS * DECOY_RADIUS) or (decoys > 1 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) <= DECOY_RADIUS * DECOY_RADIUS))
                    priority: 2
                    action: |
                      mark_track(x, y, wrap180(netAngle), abs(netDistance - d0))
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                  # change GIVE_UP: the foot of a dead end met again is an obstacle: marked, backed away
                  # from (DECOY_BACKUP: turning on the foot keeps the robot tilted there), the grid chooses
                  - target: Bump Backup
                    guard: hill_detected(accelX, accelY) and tilt + 1 >= HILL_TICKS and ((decoys > 0 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) <= DECOY_RADIUS * DECOY_RADIUS) or (decoys > 1 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) <= DECOY_RADIUS * DECOY_RADIUS))
                    priority: 2
                    action: |
                      mark_track(x, y, wrap180(netAngle), abs(netDistance - d0))
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      blocked = wrap180(netAngle)
                      mark_obstacle(x, y, blocked)
                      rebump = 0
                      backup = DECOY_BACKUP
                      off_foot = True
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                      tilt = 0
                  # thesis 3.2.4 Drive: the wall sensor's Boolean
                  - target: Test for Hill
                    guard: wall
                    priority: 1
                    action: |
                      mark_track(x, y, wrap180(netAngle), abs(netDistance - d0))
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                  # count consecutive tilted samples ('not play': leave a press to the pause)
                  - guard: not play and hill_detected(accelX, accelY)
                    priority: -1
                    action: tilt = tilt + 1
                  - guard: not play and tilt > 0 and not hill_detected(accelX, accelY)
                    priority: -1
                    action: tilt = 0
              - name: Test for Hill
                # thesis 3.2.4: half speed while the wall sensor tells a wall from the hill
                on entry: |
                  leftWheelSpeed = SEARCH_SPEED // 2
                  rightWheelSpeed = SEARCH_SPEED // 2
                transitions:
                  # change HILL_TICKS: the bump is checked before the tilt (the thesis checked the tilt
                  # first and took a collision for the hill, 4.3)
                  - target: Bump Backup
                    guard: bumpLeft or bumpRight or (SEARCH_CLIFFS and (cliffLeft or cliffFrontLeft or cliffFrontRight or cliffRight))
                    priority: 4
                    action: |
                      if abs(netDistance - d0) < 50:
                          rebump = min(rebump + 1, 4)
                      else:
                          rebump = 0
                      backup = BACKUP_DISTANCE + REBUMP_BACKUP * rebump
                      mark_track(x, y, h0, abs(netDistance - d0))
                      x = advance_x(x, h0, abs(netDistance - d0))
                      y = advance_y(y, h0, abs(netDistance - d0))
                      blocked = wrap180(netAngle)
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                      tilt = 0
                  - target: Climb Hill
                    guard: hill_detected(accelX, accelY) and tilt + 1 >= HILL_TICKS and not ((decoys > 0 and (advance_x(x, h0, abs(netDistance - d0)) - dx1) * (advance_x(x, h0, abs(netDistance - d0)) - dx1) + (advance_y(y, h0, abs(netDistance - d0)) - dy1) * (advance_y(y, h0, abs(netDistance - d0)) - dy1) <= DECOY_RADIUS * DECOY_RADIUS) or (decoys > 1 and (advance_x(x, h0, abs(netDistance - d0)) - dx2) * (advance_x(x, h0, abs(netDistance - d0)) - dx2) + (advance_y(y, h0, abs(netDistance - d0)) - dy2) * (advance_y(y, h0, abs(netDistance - d0)) - dy2) <= DECOY_RADIUS * DECOY_RADIUS))
                    priority: 3
                    action: |
                      mark_track(x, y, h0, abs(netDistance - d0))
                      x = advance_x(x, h0, abs(netDistance - d0))
                      y = advance_y(y, h0, abs(netDistance - d0))
                  - target: Bump Backup
                    guard: hill_detected(accelX, accelY) and tilt + 1 >= HILL_TICKS and ((decoys > 0 and (advance_x(x, h0, abs(netDistance - d0)) - dx1) * (advance_x(x, h0, abs(netDistance - d0)) - dx1) + (advance_y(y, h0, abs(netDistance - d0)) - dy1) * (advance_y(y, h0, abs(netDistance - d0)) - dy1) <= DECOY_RADIUS * DECOY_RADIUS) or (decoys > 1 and (advance_x(x, h0, abs(netDistance - d0)) - dx2) * (advance_x(x, h0, abs(netDistance - d0)) - dx2) + (advance_y(y, h0, abs(netDistance - d0)) - dy2) * (advance_y(y, h0, abs(netDistance - d0)) - dy2) <= DECOY_RADIUS * DECOY_RADIUS))
                    priority: 3
                    action: |
                      mark_track(x, y, h0, abs(netDistance - d0))
                      x = advance_x(x, h0, abs(netDistance - d0))
                      y = advance_y(y, h0, abs(netDistance - d0))
                      blocked = wrap180(netAngle)
                      mark_obstacle(x, y, blocked)
                      rebump = 0
                      backup = DECOY_BACKUP
                      off_foot = True
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                      tilt = 0
                  # change WALL_FOLLOW: a wall met after FOLLOW_EVERY grid turns is followed (it leads through doorways and
                  # round the ramp to its foot, where the grid's straight legs rarely arrive)
                  - target: Follow Away
                    guard: WALL_FOLLOW and follow_next and wallSignal >= WALL_THRESHOLD and (not TILT_HOLD or tilt == 0)
                    priority: 2
                    action: |
                      mark_track(x, y, h0, abs(netDistance - d0))
                      x = advance_x(x, h0, abs(netDistance - d0))
                      y = advance_y(y, h0, abs(netDistance - d0))
                      mark_obstacle(x, y, wrap180(netAngle + WALL_SENSOR_ANGLE))
                      d0 = netDistance
                      f0 = netDistance
                      follow_next = False
                      grid_turns = 0
                      px = x
                      py = y
                      fx = x
                      fy = y
                      tilt = 0
                  # thesis 3.2.4: a wall, marked; the new heading chosen on the grid (3.2.1, 3.2.2).
                  # change TILT_HOLD: not while tilted samples are being counted - the foot of a board
                  # the wall sensor sees is then the hill, and turning away drove off it (false_hill)
                  - target: Turn
                    guard: wallSignal >= WALL_THRESHOLD and (not TILT_HOLD or tilt == 0)
                    priority: 1
                    action: |
                      mark_track(x, y, h0, abs(netDistance - d0))
                      x = advance_x(x, h0, abs(netDistance - d0))
                      y = advance_y(y, h0, abs(netDistance - d0))
                      blocked = wrap180(netAngle)
                      mark_obstacle(x, y, blocked)
                      target = choose_heading(x, y, blocked)
                      turn_sign = turn_direction(target, netAngle)
                      tilt = 0
                  # thesis 3.2.4: back to Drive when the wall sensor's value becomes false
                  - target: Drive
                    guard: not wall and not hill_detected(accelX, accelY)
                    action: |
                      mark_track(x, y, h0, abs(netDistance - d0))
                      x = advance_x(x, h0, abs(netDistance - d0))
                      y = advance_y(y, h0, abs(netDistance - d0))
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                      tilt = 0
                  - guard: not play and hill_detected(accelX, accelY)
                    priority: -1
                    action: tilt = tilt + 1
                  - guard: not play and tilt > 0 and not hill_detected(accelX, accelY)
                    priority: -1
                    action: tilt = 0
              - name: Turn
                # thesis 3.2.4 Turn, the shorter way round
                on entry: |
                  leftWheelSpeed = -turn_sign * TURN_SPEED
                  rightWheelSpeed = turn_sign * TURN_SPEED
                transitions:
                  - target: Drive
                    guard: wrap180(target - netAngle) * turn_sign <= TURN_TOLERANCE
                    action: |
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                      tilt = 0
                      grid_turns = min(grid_turns + 1, 1000)
                      follow_next = grid_turns >= FOLLOW_EVERY
              - name: Bump Backup
                # thesis 3.2.4: back up a bit
                on entry: |
                  leftWheelSpeed = -TURN_SPEED
                  rightWheelSpeed = -TURN_SPEED
                  stall = 0
                  last_d = netDistance
                transitions:
                  # change DECOY_DOWN (seventh round): a back-up from a dead end's foot (off_foot, set where
                  # DECOY_BACKUP is chosen) goes down its fall line instead, from the first tick (one tick
                  # of the back-up's command, < 0.1 mm). Blind, it reversed the heading the follower or a
                  # Turn had left on the foot, and backed up the board: 13 of the 14 falls on the 1 600
                  # design worlds (design 3751 at 548.4 s: z 0 -> 0.03 m)
                  - target: Decoy Stop
                    guard: DECOY_DOWN and off_foot
                    priority: 1
                  # change REBUMP_BACKUP: pinned (bump after bump with no drive between) backs up further
                  - target: Bump Turn
                    guard: abs(netDistance - d0) >= backup or (STALL_TICKS > 0 and stall >= STALL_TICKS)
                    action: |
                      off_foot = False
                      mark_track(x, y, h0 + 180.0, abs(netDistance - d0))
                      x = advance_x(x, h0, -abs(netDistance - d0))
                      y = advance_y(y, h0, -abs(netDistance - d0))
                      a0 = netAngle
                  # change STALL_TICKS: a back-up blocked from behind (no odometry change) ends
                  # anyway; otherwise the robot pushes backwards for ever ('stuck', design world 92)
                  - guard: not play and netDistance == last_d
                    priority: -1
                    action: stall = stall + 1
                  - guard: not play and netDistance != last_d
                    priority: -1
                    action: |
                      stall = 0
                      last_d = netDistance
              - name: Decoy Stop
                # change DECOY_DOWN: stand still until the stop's deceleration has passed (AIM_SETTLE), then
                # smooth the tilt (AIM_TICKS); still tilted: turn down the fall line, else choose on the grid
                on entry: |
                  leftWheelSpeed = 0
                  rightWheelSpeed = 0
                  n = 0
                  ax_f = accelX
                  ay_f = accelY
                  off_foot = False
                transitions:
                  - target: Decoy Turn
                    guard: n >= AIM_SETTLE + AIM_TICKS and hill_detected(ax_f, ay_f)
                    action: |
                      dn_h = wrap180(netAngle + math.degrees(math.atan2(-ay_f, -ax_f)))
                      turn_sign = turn_direction(dn_h, netAngle)
                      dedge = 0
                  - target: Turn
                    guard: n >= AIM_SETTLE + AIM_TICKS and not hill_detected(ax_f, ay_f)
                    action: |
                      target = choose_heading(x, y, blocked)
                      turn_sign = turn_direction(target, netAngle)
                      tilt = 0
                  - guard: not play
                    priority: -1
                    action: |
                      n = n + 1
                      if n > AIM_SETTLE:
                          ax_f = ax_f + ACCEL_FILTER * (accelX - ax_f)
                          ay_f = ay_f + ACCEL_FILTER * (accelY - ay_f)
              - name: Decoy Turn
                # the shorter way to the downhill heading, slowly (on the board, as Turn Down)
                on entry: |
                  leftWheelSpeed = -turn_sign * CLIMB_TURN_SPEED
                  rightWheelSpeed = turn_sign * CLIMB_TURN_SPEED
                transitions:
                  - target: Decoy Drive
                    guard: wrap180(dn_h - netAngle) * turn_sign <= TURN_TOLERANCE
                    priority: 2
                    action: |
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                  # change DECOY_EDGE: the wheel that moves forward in the turn (the left one turning
                  # clockwise) drove over the side edge its cliff sensor had seen for 1.5 s; a dropped drive
                  # wheel has no traction and the robot then pivots about it (design 2510 at 1 715.6 s)
                  - target: Decoy Back
                    guard: dedge < DECOY_EDGE and ((turn_sign < 0 and (cliffLeft or cliffFrontLeft)) or (turn_sign > 0 and (cliffRight or cliffFrontRight)))
                    priority: 1
                    action: |
                      dedge = dedge + 1
                      d0 = netDistance
              - name: Decoy Back
                # change DECOY_EDGE: back up DECOY_EDGE_BACK mm, away from the edge ahead of that wheel
                on entry: |
                  leftWheelSpeed = -CLIMB_TURN_SPEED
                  rightWheelSpeed = -CLIMB_TURN_SPEED
                  stall = 0
                  last_d = netDistance
                transitions:
                  - target: Decoy Turn
                    guard: abs(netDistance - d0) >= DECOY_EDGE_BACK or (STALL_TICKS > 0 and stall >= STALL_TICKS)
                    action: |
                      x = advance_x(x, wrap180(netAngle), -abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), -abs(netDistance - d0))
                  - guard: not play and netDistance == last_d
                    priority: -1
                    action: stall = stall + 1
                  - guard: not play and netDistance != last_d
                    priority: -1
                    action: |
                      stall = 0
                      last_d = netDistance
              - name: Decoy Drive
                # downhill until level (Drive Down's FLAT_TICKS after DOWN_SETTLE), or a bump, an edge or
                # DECOY_BACKUP mm; then the grid chooses, the uphill heading blocked
                on entry: |
                  leftWheelSpeed = CLIMB_SPEED
                  rightWheelSpeed = CLIMB_SPEED
                  n = 0
                  flat = 0
                transitions:
                  - target: Turn
                    guard: (n >= DOWN_SETTLE and flat + 1 >= FLAT_TICKS and not hill_detected(accelX, accelY)) or abs(netDistance - d0) >= DECOY_BACKUP or bumpLeft or bumpRight or cliffLeft or cliffFrontLeft or cliffFrontRight or cliffRight
                    action: |
                      mark_track(x, y, h0, abs(netDistance - d0))
                      x = advance_x(x, h0, abs(netDistance - d0))
                      y = advance_y(y, h0, abs(netDistance - d0))
                      blocked = wrap180(dn_h + 180.0)
                      target = choose_heading(x, y, blocked)
                      turn_sign = turn_direction(target, netAngle)
                      tilt = 0
                  - guard: not play
                    priority: -1
                    action: |
                      n = n + 1
                      if hill_detected(accelX, accelY):
                          flat = 0
                      else:
                          flat = flat + 1
              - name: Bump Turn
                # thesis 3.2.4: turn toward the obstacle until the wall sensor sees it (search.yaml)
                on entry: |
                  leftWheelSpeed = -TURN_SPEED
                  rightWheelSpeed = TURN_SPEED
                transitions:
                  # change BUMP_FOLLOW (fourth round): the obstacle now on the right is followed, as a wall the
                  # wall sensor met first is - a bumped ramp side leads round to the foot; a bumped block is
                  # circled once (FOLLOW_CLOSE ends the follow where it began)
                  - target: Follow Straight
                    guard: BUMP_FOLLOW and WALL_FOLLOW and follow_next and wallSignal >= WALL_THRESHOLD
                    priority: 2
                    action: |
                      mark_obstacle(x, y, wrap180(netAngle + WALL_SENSOR_ANGLE))
                      d0 = netDistance
                      f0 = netDistance
                      follow_next = False
                      grid_turns = 0
                      px = x
                      py = y
                      fx = x
                      fy = y
                      tilt = 0
                  - target: Turn
                    guard: wallSignal >= WALL_THRESHOLD
                    priority: 1
                    action: |
                      mark_obstacle(x, y, wrap180(netAngle + WALL_SENSOR_ANGLE))
                      target = choose_heading(x, y, blocked)
                      turn_sign = turn_direction(target, netAngle)
                  # change BLIND_FOLLOW (ninth round): turned BUMP_TURN_LIMIT and the wall sensor never saw
                  # what was bumped - an obstacle below the sensor, mostly a ramp board's low side (its foot
                  # a few decimetres on); follow it anyway, starting with the veer toward it (Follow Toward)
                  - target: Follow Toward
                    guard: BLIND_FOLLOW and BUMP_FOLLOW and WALL_FOLLOW and follow_next and wallSignal < WALL_THRESHOLD and abs(wrap180(netAngle - a0)) >= BUMP_TURN_LIMIT
                    priority: 1
                    action: |
                      mark_obstacle(x, y, blocked)
                      d0 = netDistance
                      f0 = netDistance
                      follow_next = False
                      grid_turns = 0
                      px = x
                      py = y
                      fx = x
                      fy = y
                      tilt = 0
                  - target: Turn
                    guard: abs(wrap180(netAngle - a0)) >= BUMP_TURN_LIMIT
                    action: |
                      mark_obstacle(x, y, blocked)
                      target = choose_heading(x, y, blocked)
                      turn_sign = turn_direction(target, netAngle)
              # change WALL_FOLLOW: follow the wall on the right (the wall sensor looks 45 deg forward
              # right, SPEC §3) by three Moore states - straight, veer toward, veer away - chosen from
              # wallSignal; dead reckoning integrates the curved track tick by tick.
              - name: Follow Straight
                on entry: |
                  leftWheelSpeed = FOLLOW_SPEED
                  rightWheelSpeed = FOLLOW_SPEED
                transitions:
                  - target: Bump Backup
                    guard: (bumpLeft or bumpRight or (SEARCH_CLIFFS and (cliffLeft or cliffFrontLeft or cliffFrontRight or cliffRight))) and (abs(netDistance - f0) >= FOLLOW_DISTANCE or (FOLLOW_CLOSE > 0.0 and abs(netDistance - f0) >= FOLLOW_LOOP_MIN and (x - fx) * (x - fx) + (y - fy) * (y - fy) <= FOLLOW_CLOSE * FOLLOW_CLOSE))
                    priority: 5
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      blocked = wrap180(netAngle)
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                      tilt = 0
                  - target: Follow Backup
                    guard: bumpLeft or bumpRight or (SEARCH_CLIFFS and (cliffLeft or cliffFrontLeft or cliffFrontRight or cliffRight))
                    priority: 4
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      mark_obstacle(x, y, wrap180(netAngle))
                      d0 = netDistance
                      tilt = 0
                  - target: Climb Hill
                    guard: hill_detected(accelX, accelY) and tilt + 1 >= HILL_TICKS and not ((decoys > 0 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) <= DECOY_RADIUS * DECOY_RADIUS) or (decoys > 1 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) <= DECOY_RADIUS * DECOY_RADIUS))
                    priority: 3
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                  - target: Bump Backup
                    guard: hill_detected(accelX, accelY) and tilt + 1 >= HILL_TICKS and ((decoys > 0 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) <= DECOY_RADIUS * DECOY_RADIUS) or (decoys > 1 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) <= DECOY_RADIUS * DECOY_RADIUS))
                    priority: 3
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      blocked = wrap180(netAngle)
                      mark_obstacle(x, y, blocked)
                      rebump = 0
                      backup = DECOY_BACKUP
                      off_foot = True
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                      tilt = 0
                  # the follow is over (FOLLOW_DISTANCE, or a closed loop: FOLLOW_CLOSE): the grid chooses the next
                  # heading (thesis 3.2.2), away from the wall
                  - target: Turn
                    guard: (abs(netDistance - f0) >= FOLLOW_DISTANCE or (FOLLOW_CLOSE > 0.0 and abs(netDistance - f0) >= FOLLOW_LOOP_MIN and (x - fx) * (x - fx) + (y - fy) * (y - fy) <= FOLLOW_CLOSE * FOLLOW_CLOSE))
                    priority: 2
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      d0 = netDistance
                      blocked = wrap180(netAngle - 90.0)
                      target = choose_heading(x, y, blocked)
                      turn_sign = turn_direction(target, netAngle)
                      tilt = 0
                  - target: Follow Toward
                    guard: wallSignal < FOLLOW_FAR
                    priority: 1
                  - target: Follow Away
                    guard: wallSignal > FOLLOW_NEAR
                  # every tick: integrate the curved track, count tilted samples; change FOLLOW_MARK: visit
                  # each grid cell the track enters (mark_track over 1 mm from its centre visits exactly it), so the
                  # grid knows what the follow covered (before, only its bumps were marked, and the least-visited
                  # heading of thesis 3.2.2 led back along the walls already followed)
                  - guard: not play and hill_detected(accelX, accelY)
                    priority: -1
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      d0 = netDistance
                      tilt = tilt + 1
                      if FOLLOW_MARK and (math.floor(x + GRID_CELLS * 0.5) != math.floor(px + GRID_CELLS * 0.5) or math.floor(y + GRID_CELLS * 0.5) != math.floor(py + GRID_CELLS * 0.5)):
                          mark_track(math.floor(x + GRID_CELLS * 0.5) + 0.5 - GRID_CELLS * 0.5, math.floor(y + GRID_CELLS * 0.5) + 0.5 - GRID_CELLS * 0.5, 0.0, 1.0)
                          px = x
                          py = y
                  - guard: not play and not hill_detected(accelX, accelY)
                    priority: -1
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      d0 = netDistance
                      tilt = 0
                      if FOLLOW_MARK and (math.floor(x + GRID_CELLS * 0.5) != math.floor(px + GRID_CELLS * 0.5) or math.floor(y + GRID_CELLS * 0.5) != math.floor(py + GRID_CELLS * 0.5)):
                          mark_track(math.floor(x + GRID_CELLS * 0.5) + 0.5 - GRID_CELLS * 0.5, math.floor(y + GRID_CELLS * 0.5) + 0.5 - GRID_CELLS * 0.5, 0.0, 1.0)
                          px = x
                          py = y
              - name: Follow Toward
                on entry: |
                  leftWheelSpeed = FOLLOW_SPEED
                  rightWheelSpeed = FOLLOW_INNER
                transitions:
                  - target: Bump Backup
                    guard: (bumpLeft or bumpRight or (SEARCH_CLIFFS and (cliffLeft or cliffFrontLeft or cliffFrontRight or cliffRight))) and (abs(netDistance - f0) >= FOLLOW_DISTANCE or (FOLLOW_CLOSE > 0.0 and abs(netDistance - f0) >= FOLLOW_LOOP_MIN and (x - fx) * (x - fx) + (y - fy) * (y - fy) <= FOLLOW_CLOSE * FOLLOW_CLOSE))
                    priority: 5
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      blocked = wrap180(netAngle)
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                      tilt = 0
                  - target: Follow Backup
                    guard: bumpLeft or bumpRight or (SEARCH_CLIFFS and (cliffLeft or cliffFrontLeft or cliffFrontRight or cliffRight))
                    priority: 4
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      mark_obstacle(x, y, wrap180(netAngle))
                      d0 = netDistance
                      tilt = 0
                  - target: Climb Hill
                    guard: hill_detected(accelX, accelY) and tilt + 1 >= HILL_TICKS and not ((decoys > 0 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) <= DECOY_RADIUS * DECOY_RADIUS) or (decoys > 1 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) <= DECOY_RADIUS * DECOY_RADIUS))
                    priority: 3
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                  - target: Bump Backup
                    guard: hill_detected(accelX, accelY) and tilt + 1 >= HILL_TICKS and ((decoys > 0 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) <= DECOY_RADIUS * DECOY_RADIUS) or (decoys > 1 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) <= DECOY_RADIUS * DECOY_RADIUS))
                    priority: 3
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      blocked = wrap180(netAngle)
                      mark_obstacle(x, y, blocked)
                      rebump = 0
                      backup = DECOY_BACKUP
                      off_foot = True
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                      tilt = 0
                  # the follow is over (FOLLOW_DISTANCE, or a closed loop: FOLLOW_CLOSE): the grid chooses the next
                  # heading (thesis 3.2.2), away from the wall
                  - target: Turn
                    guard: (abs(netDistance - f0) >= FOLLOW_DISTANCE or (FOLLOW_CLOSE > 0.0 and abs(netDistance - f0) >= FOLLOW_LOOP_MIN and (x - fx) * (x - fx) + (y - fy) * (y - fy) <= FOLLOW_CLOSE * FOLLOW_CLOSE))
                    priority: 2
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      d0 = netDistance
                      blocked = wrap180(netAngle - 90.0)
                      target = choose_heading(x, y, blocked)
                      turn_sign = turn_direction(target, netAngle)
                      tilt = 0
                  - target: Follow Straight
                    guard: wallSignal >= FOLLOW_FAR
                    priority: 1
                  # every tick: integrate the curved track, count tilted samples; change FOLLOW_MARK: visit
                  # each grid cell the track enters (mark_track over 1 mm from its centre visits exactly it), so the
                  # grid knows what the follow covered (before, only its bumps were marked, and the least-visited
                  # heading of thesis 3.2.2 led back along the walls already followed)
                  - guard: not play and hill_detected(accelX, accelY)
                    priority: -1
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      d0 = netDistance
                      tilt = tilt + 1
                      if FOLLOW_MARK and (math.floor(x + GRID_CELLS * 0.5) != math.floor(px + GRID_CELLS * 0.5) or math.floor(y + GRID_CELLS * 0.5) != math.floor(py + GRID_CELLS * 0.5)):
                          mark_track(math.floor(x + GRID_CELLS * 0.5) + 0.5 - GRID_CELLS * 0.5, math.floor(y + GRID_CELLS * 0.5) + 0.5 - GRID_CELLS * 0.5, 0.0, 1.0)
                          px = x
                          py = y
                  - guard: not play and not hill_detected(accelX, accelY)
                    priority: -1
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      d0 = netDistance
                      tilt = 0
                      if FOLLOW_MARK and (math.floor(x + GRID_CELLS * 0.5) != math.floor(px + GRID_CELLS * 0.5) or math.floor(y + GRID_CELLS * 0.5) != math.floor(py + GRID_CELLS * 0.5)):
                          mark_track(math.floor(x + GRID_CELLS * 0.5) + 0.5 - GRID_CELLS * 0.5, math.floor(y + GRID_CELLS * 0.5) + 0.5 - GRID_CELLS * 0.5, 0.0, 1.0)
                          px = x
                          py = y
              - name: Follow Away
                on entry: |
                  leftWheelSpeed = FOLLOW_INNER
                  rightWheelSpeed = FOLLOW_SPEED
                transitions:
                  - target: Bump Backup
                    guard: (bumpLeft or bumpRight or (SEARCH_CLIFFS and (cliffLeft or cliffFrontLeft or cliffFrontRight or cliffRight))) and (abs(netDistance - f0) >= FOLLOW_DISTANCE or (FOLLOW_CLOSE > 0.0 and abs(netDistance - f0) >= FOLLOW_LOOP_MIN and (x - fx) * (x - fx) + (y - fy) * (y - fy) <= FOLLOW_CLOSE * FOLLOW_CLOSE))
                    priority: 5
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      blocked = wrap180(netAngle)
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                      tilt = 0
                  - target: Follow Backup
                    guard: bumpLeft or bumpRight or (SEARCH_CLIFFS and (cliffLeft or cliffFrontLeft or cliffFrontRight or cliffRight))
                    priority: 4
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      mark_obstacle(x, y, wrap180(netAngle))
                      d0 = netDistance
                      tilt = 0
                  - target: Climb Hill
                    guard: hill_detected(accelX, accelY) and tilt + 1 >= HILL_TICKS and not ((decoys > 0 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) <= DECOY_RADIUS * DECOY_RADIUS) or (decoys > 1 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) <= DECOY_RADIUS * DECOY_RADIUS))
                    priority: 3
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                  - target: Bump Backup
                    guard: hill_detected(accelX, accelY) and tilt + 1 >= HILL_TICKS and ((decoys > 0 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx1) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy1) <= DECOY_RADIUS * DECOY_RADIUS) or (decoys > 1 and (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) * (advance_x(x, wrap180(netAngle), abs(netDistance - d0)) - dx2) + (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) * (advance_y(y, wrap180(netAngle), abs(netDistance - d0)) - dy2) <= DECOY_RADIUS * DECOY_RADIUS))
                    priority: 3
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      blocked = wrap180(netAngle)
                      mark_obstacle(x, y, blocked)
                      rebump = 0
                      backup = DECOY_BACKUP
                      off_foot = True
                      d0 = netDistance
                      h0 = wrap180(netAngle)
                      tilt = 0
                  # the follow is over (FOLLOW_DISTANCE, or a closed loop: FOLLOW_CLOSE): the grid chooses the next
                  # heading (thesis 3.2.2), away from the wall
                  - target: Turn
                    guard: (abs(netDistance - f0) >= FOLLOW_DISTANCE or (FOLLOW_CLOSE > 0.0 and abs(netDistance - f0) >= FOLLOW_LOOP_MIN and (x - fx) * (x - fx) + (y - fy) * (y - fy) <= FOLLOW_CLOSE * FOLLOW_CLOSE))
                    priority: 2
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      d0 = netDistance
                      blocked = wrap180(netAngle - 90.0)
                      target = choose_heading(x, y, blocked)
                      turn_sign = turn_direction(target, netAngle)
                      tilt = 0
                  - target: Follow Straight
                    guard: wallSignal <= FOLLOW_NEAR
                    priority: 1
                  # every tick: integrate the curved track, count tilted samples; change FOLLOW_MARK: visit
                  # each grid cell the track enters (mark_track over 1 mm from its centre visits exactly it), so the
                  # grid knows what the follow covered (before, only its bumps were marked, and the least-visited
                  # heading of thesis 3.2.2 led back along the walls already followed)
                  - guard: not play and hill_detected(accelX, accelY)
                    priority: -1
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      d0 = netDistance
                      tilt = tilt + 1
                      if FOLLOW_MARK and (math.floor(x + GRID_CELLS * 0.5) != math.floor(px + GRID_CELLS * 0.5) or math.floor(y + GRID_CELLS * 0.5) != math.floor(py + GRID_CELLS * 0.5)):
                          mark_track(math.floor(x + GRID_CELLS * 0.5) + 0.5 - GRID_CELLS * 0.5, math.floor(y + GRID_CELLS * 0.5) + 0.5 - GRID_CELLS * 0.5, 0.0, 1.0)
                          px = x
                          py = y
                  - guard: not play and not hill_detected(accelX, accelY)
                    priority: -1
                    action: |
                      x = advance_x(x, wrap180(netAngle), abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), abs(netDistance - d0))
                      d0 = netDistance
                      tilt = 0
                      if FOLLOW_MARK and (math.floor(x + GRID_CELLS * 0.5) != math.floor(px + GRID_CELLS * 0.5) or math.floor(y + GRID_CELLS * 0.5) != math.floor(py + GRID_CELLS * 0.5)):
                          mark_track(math.floor(x + GRID_CELLS * 0.5) + 0.5 - GRID_CELLS * 0.5, math.floor(y + GRID_CELLS * 0.5) + 0.5 - GRID_CELLS * 0.5, 0.0, 1.0)
                          px = x
                          py = y
              - name: Follow Backup
                # a bump while following: back up, then turn away from the wall ahead
                on entry: |
                  leftWheelSpeed = -TURN_SPEED
                  rightWheelSpeed = -TURN_SPEED
                  stall = 0
                  last_d = netDistance
                transitions:
                  - target: Follow Turn
                    guard: abs(netDistance - d0) >= BACKUP_DISTANCE or (STALL_TICKS > 0 and stall >= STALL_TICKS)
                    action: |
                      x = advance_x(x, wrap180(netAngle), -abs(netDistance - d0))
                      y = advance_y(y, wrap180(netAngle), -abs(netDistance - d0))
                      d0 = netDistance
                      a0 = netAngle
                  # change STALL_TICKS: a back-up blocked from behind (no odometry change) ends
                  # anyway; otherwise the robot pushes backwards for ever ('stuck', design world 92)
                  - guard: not play and netDistance == last_d
                    priority: -1
                    action: stall = stall + 1
                  - guard: not play and netDistance != last_d
                    priority: -1
                    action: |
                      stall = 0
                      last_d = netDistance
              - name: Follow Turn
                on entry: |
                  leftWheelSpeed = -TURN_SPEED
                  rightWheelSpeed = TURN_SPEED
                transitions:
                  - target: Follow Straight
                    guard: abs(wrap180(netAngle - a0)) >= FOLLOW_BUMP_TURN
                    action: d0 = netDistance
              - name: Climb Hill
                # thesis 3.2.4: the hill has been found
                type: final
                on entry: |
                  leftWheelSpeed = 0
                  rightWheelSpeed = 0
          - name: Climb
            initial: Aim
            states:
              - name: Aim
                # change AIM: stand still, let the stop's deceleration pass (AIM_SETTLE), average the
                # tilt over AIM_TICKS samples; up = heading + atan2(accelY, accelX) (thesis 3.3.1 found
                # the same direction by turning and watching accelX).
                on entry: |
                  leftWheelSpeed = 0
                  rightWheelSpeed = 0
                  n = 0
                  sx = 0.0
                  sy = 0.0
                  climb_bumps = 0
                  retreat = False
                transitions:
                  - target: Turn Up
                    guard: n >= AIM_SETTLE + AIM_TICKS
                    priority: 1
                    action: |
                      up_angle = wrap180(netAngle)
                      if AIM:
                          up_angle = wrap180(netAngle + math.degrees(math.atan2(sy, sx)))
                      turn_sign = turn_direction(up_angle, netAngle)
                  - guard: not play
                    action: |
                      n = n + 1
                      if n > AIM_SETTLE:
                          sx = sx + accelX
                          sy = sy + accelY
              - name: Turn Up
                # thesis 3.3.3 Turn Up, the shorter way
                on entry: |
                  leftWheelSpeed = -turn_sign * CLIMB_TURN_SPEED
                  rightWheelSpeed = turn_sign * CLIMB_TURN_SPEED
                transitions:
                  - target: Drive Up
                    guard: wrap180(up_angle - netAngle) * turn_sign <= TURN_TOLERANCE
              - name: Drive Up
                # thesis 3.3.3 Drive Up, at CLIMB_SPEED
                on entry: |
                  leftWheelSpeed = CLIMB_SPEED
                  rightWheelSpeed = CLIMB_SPEED
                  n = 0
                  d0 = netDistance
                  ax_f = accelX
                  ay_f = accelY
                transitions:
                  # change SIDE_STEP: a side cliff sensor (at 7 cm forward, 14 cm out) fires before the
                  # front ones (15 cm forward) at a side edge, after them at the top edge: a side edge
                  # (checked before the top).
                  - target: Up Avoid Backup
                    guard: cliffLeft
                    priority: 6
                    action: |
                      avoid_sign = -1
                      d0 = netDistance
                      avoid_turn = AVOID_TURN
                      avoid_drive = AVOID_DRIVE
                      if SIDE_STEP:
                          avoid_turn = EDGE_TURN
                          avoid_drive = EDGE_DRIVE
                          prefer = -1
                  - target: Up Avoid Backup
                    guard: cliffRight
                    priority: 5
                    action: |
                      avoid_sign = 1
                      d0 = netDistance
                      avoid_turn = AVOID_TURN
                      avoid_drive = AVOID_DRIVE
                      if SIDE_STEP:
                          avoid_turn = EDGE_TURN
                          avoid_drive = EDGE_DRIVE
                          prefer = 1
                  # thesis 3.3.3: a front cliff sensor is the top edge; down is the way it came.
                  # change TOP_BACKUP: back up first - the wheels (12 cm out) sweep a 12 cm circle in the
                  # turn, and at CLIMB_SPEED v the robot stops v^2/(2 * 0.5 m/s2) past the sensor's 15 cm
                  - target: Turn Down
                    guard: (cliffFrontLeft or cliffFrontRight) and TOP_BACKUP == 0
                    priority: 4
                    action: |
                      down_angle = wrap180(up_angle + 180.0)
                      turn_sign = turn_direction(down_angle, netAngle)
                      prefer = 0
                      esc = 0
                  - target: Top Backup
                    guard: (cliffFrontLeft or cliffFrontRight) and TOP_BACKUP > 0
                    priority: 4
                    action: |
                      down_angle = wrap180(up_angle + 180.0)
                      turn_sign = turn_direction(down_angle, netAngle)
                      prefer = 0
                      esc = 0
                      d0 = netDistance
                  # thesis 3.3.3: an obstacle on the ramp, avoided away from the bumped side - or the
                  # way an edge met earlier says (change AVOID_CLIFFS)
                  # change GIVE_UP: bumped GIVE_UP times on the way up - a dead end (its high end against a
                  # wall or a box the detours do not pass): back down, then search on (Drive Down)
                  - target: Turn Down
                    guard: GIVE_UP > 0 and (bumpLeft or bumpRight) and climb_bumps + 1 >= GIVE_UP
                    priority: 3
                    action: |
                      retreat = True
                      down_angle = wrap180(up_angle + 180.0)
                      turn_sign = turn_direction(down_angle, netAngle)
                      prefer = 0
                      esc = 0
                  - target: Up Avoid Backup
                    guard: bumpLeft or bumpRight
                    priority: 2
                    action: |
                      climb_bumps = climb_bumps + 1
                      if AVOID_GROW == 0 or esc == 0:
                          avoid_sign = 1
                          if bumpLeft:
                              avoid_sign = -1
                      if AVOID_CLIFFS and prefer != 0:
                          avoid_sign = prefer
                      d0 = netDistance
                      avoid_turn = AVOID_TURN
                      avoid_drive = AVOID_DRIVE + AVOID_GROW * esc
                      esc = min(esc + 1, 5)
                  # change REALIGN: off the fall line by more than ALIGN_TOL: re-aim
                  - target: Turn Up
                    guard: REALIGN and n >= ALIGN_SETTLE and hill_detected(ax_f, ay_f) and abs(math.degrees(math.atan2(ay_f, ax_f))) > ALIGN_TOL
                    priority: 1
                    action: |
                      up_angle = wrap180(netAngle + math.degrees(math.atan2(ay_f, ax_f)))
                      turn_sign = turn_direction(up_angle, netAngle)
                  - guard: not play
                    action: |
                      n = n + 1
                      ax_f = ax_f + ACCEL_FILTER * (accelX - ax_f)
                      ay_f = ay_f + ACCEL_FILTER * (accelY - ay_f)
                      if abs(netDistance - d0) >= AVOID_CLEAR:
                          esc = 0
                          climb_bumps = 0
              - name: Up Avoid Backup
                # thesis 3.3.3: drive backward
                on entry: |
                  leftWheelSpeed = -CLIMB_SPEED
                  rightWheelSpeed = -CLIMB_SPEED
                  stall = 0
                  last_d = netDistance
                transitions:
                  - target: Up Avoid Turn
                    guard: abs(netDistance - d0) >= BACKUP_DISTANCE or (STALL_TICKS > 0 and stall >= STALL_TICKS)
                    action: a0 = netAngle
                  # change STALL_TICKS: a back-up blocked from behind (no odometry change) ends
                  # anyway; otherwise the robot pushes backwards for ever ('stuck', design world 92)
                  # change AVOID_EDGES: an edge seen backing up or turning is remembered as one met in
                  # the avoid drive is (holdout 19147: the front right sensor saw a decoy's side while
                  # backing up, the next fan turn dropped the right wheel over it)
                  - guard: not play and netDistance == last_d
                    priority: -1
                    action: |
                      stall = stall + 1
                      if AVOID_EDGES and (cliffRight or cliffFrontRight):
                          prefer = 1
                      if AVOID_EDGES and (cliffLeft or cliffFrontLeft):
                          prefer = -1
                  - guard: not play and netDistance != last_d
                    priority: -1
                    action: |
                      stall = 0
                      last_d = netDistance
                      if AVOID_EDGES and (cliffRight or cliffFrontRight):
                          prefer = 1
                      if AVOID_EDGES and (cliffLeft or cliffFrontLeft):
                          prefer = -1
              - name: Up Avoid Turn
                # thesis 3.3.3: turn away from the side it was seen on; change TURN_COARSE: at
                # AVOID_TURN_FAST until TURN_COARSE deg are left (the fan's 90-150 deg turns took 4-7 s)
                on entry: |
                  leftWheelSpeed = -avoid_sign * AVOID_TURN_FAST
                  rightWheelSpeed = avoid_sign * AVOID_TURN_FAST
                transitions:
                  - target: Up Avoid Drive
                    guard: abs(wrap180(netAngle - a0)) >= avoid_turn
                    priority: 2
                    action: d0 = netDistance
                  - target: Finish Up Avoid Turn
                    guard: abs(wrap180(netAngle - a0)) + TURN_COARSE >= avoid_turn
                    priority: 1
                  - guard: not play and AVOID_EDGES and (cliffLeft or cliffFrontLeft or cliffRight or cliffFrontRight)
                    priority: -1
                    action: |
                      if AVOID_EDGES and (cliffRight or cliffFrontRight):
                          prefer = 1
                      if AVOID_EDGES and (cliffLeft or cliffFrontLeft):
                          prefer = -1
              - name: Finish Up Avoid Turn
                # the last TURN_COARSE deg of Up Avoid Turn at CLIMB_TURN_SPEED
                on entry: |
                  leftWheelSpeed = -avoid_sign * CLIMB_TURN_SPEED
                  rightWheelSpeed = avoid_sign * CLIMB_TURN_SPEED
                transitions:
                  - target: Up Avoid Drive
                    guard: abs(wrap180(netAngle - a0)) >= avoid_turn
                    action: d0 = netDistance
                  - guard: not play and AVOID_EDGES and (cliffLeft or cliffFrontLeft or cliffRight or cliffFrontRight)
                    priority: -1
                    action: |
                      if AVOID_EDGES and (cliffRight or cliffFrontRight):
                          prefer = 1
                      if AVOID_EDGES and (cliffLeft or cliffFrontLeft):
                          prefer = -1
              - name: Up Avoid Drive
                # thesis 3.3.3: drive on
                on entry: |
                  leftWheelSpeed = CLIMB_SPEED
                  rightWheelSpeed = CLIMB_SPEED
                transitions:
                  # change AVOID_CLIFFS: an edge met while avoiding: back up and go the other way from
                  # now on (the thesis drove its 200 mm blind, off the ramp's side)
                  - target: Up Avoid Backup
                    guard: AVOID_CLIFFS and (cliffLeft or cliffFrontLeft)
                    priority: 4
                    action: |
                      avoid_sign = -1
                      prefer = -1
                      d0 = netDistance
                      avoid_turn = AVOID_TURN
                      avoid_drive = EDGE_DRIVE
                  - target: Up Avoid Backup
                    guard: AVOID_CLIFFS and (cliffRight or cliffFrontRight)
                    priority: 3
                    action: |
                      avoid_sign = 1
                      prefer = 1
                      d0 = netDistance
                      avoid_turn = AVOID_TURN
                      avoid_drive = EDGE_DRIVE
                  # change AVOID_GIVE_UP: GIVE_UP counts the bumps of the avoid drive too - a detour that
                  # bumps at every heading never reaches Drive Up's check (with AVOID_FAN at a decoy's
                  # backstop: 3 400 s of avoid turns, design world 2030)
                  - target: Turn Down
                    guard: AVOID_GIVE_UP and GIVE_UP > 0 and (bumpLeft or bumpRight) and climb_bumps + 1 >= GIVE_UP
                    priority: 2
                    action: |
                      retreat = True
                      down_angle = wrap180(up_angle + 180.0)
                      turn_sign = turn_direction(down_angle, netAngle)
                      prefer = 0
                      esc = 0
                  # another obstacle while avoiding: further the way an edge said (an edge on one side
                  # and a box ahead: go round the box on its other side), else the other way
                  - target: Up Avoid Backup
                    guard: AVOID_CLIFFS and (bumpLeft or bumpRight)
                    priority: 1
                    action: |
                      climb_bumps = climb_bumps + 1
                      if AVOID_GROW == 0:
                          avoid_sign = -avoid_sign
                      if prefer != 0:
                          avoid_sign = prefer
                      d0 = netDistance
                      # change AVOID_FAN: not back to the heading just bumped (design 13052: 30 bumps
                      # swinging between two blocked headings 30 deg apart, then given up on the hill)
                      if AVOID_FAN and prefer == 0 and AVOID_GROW == 0:
                          avoid_turn = min(avoid_turn + AVOID_TURN, AVOID_FAN_MAX)
                      else:
                          avoid_turn = AVOID_TURN
                      avoid_drive = AVOID_DRIVE + AVOID_GROW * esc
                      esc = min(esc + 1, 5)
                  - target: Turn Up
                    guard: abs(netDistance - d0) >= avoid_drive
                    action: turn_sign = turn_direction(up_angle, netAngle)
              - name: Top Backup
                # change TOP_BACKUP: away from the top edge before turning down
                on entry: |
                  leftWheelSpeed = -CLIMB_TURN_SPEED
                  rightWheelSpeed = -CLIMB_TURN_SPEED
                  stall = 0
                  last_d = netDistance
                transitions:
                  - target: Turn Down
                    guard: abs(netDistance - d0) >= TOP_BACKUP or (STALL_TICKS > 0 and stall >= STALL_TICKS)
                  - guard: not play and netDistance == last_d
                    priority: -1
                    action: stall = stall + 1
                  - guard: not play and netDistance != last_d
                    priority: -1
                    action: |
                      stall = 0
                      last_d = netDistance
              - name: Turn Down
                # thesis 3.3.3 Turn Down, the shorter way; change TURN_COARSE: at DOWN_TURN_FAST until
                # TURN_COARSE deg are left, then Finish Turn Down at CLIMB_TURN_SPEED (braking from a fast
                # turn overshoots; the 180 deg at CLIMB_TURN_SPEED alone took 7-8 s)
                on entry: |
                  leftWheelSpeed = -turn_sign * DOWN_TURN_FAST
                  rightWheelSpeed = turn_sign * DOWN_TURN_FAST
                transitions:
                  - target: Drive Down
                    guard: wrap180(down_angle - netAngle) * turn_sign <= TURN_TOLERANCE and STOP_TICKS == 0
                    priority: 3
                  - target: Stop Down
                    guard: wrap180(down_angle - netAngle) * turn_sign <= TURN_TOLERANCE and STOP_TICKS > 0
                    priority: 2
                  - target: Finish Turn Down
                    guard: wrap180(down_angle - netAngle) * turn_sign <= TURN_COARSE
                    priority: 1
              - name: Finish Turn Down
                # the last TURN_COARSE deg of Turn Down at CLIMB_TURN_SPEED
                on entry: |
                  leftWheelSpeed = -turn_sign * CLIMB_TURN_SPEED
                  rightWheelSpeed = turn_sign * CLIMB_TURN_SPEED
                transitions:
                  - target: Drive Down
                    guard: wrap180(down_angle - netAngle) * turn_sign <= TURN_TOLERANCE and STOP_TICKS == 0
                    priority: 2
                  - target: Stop Down
                    guard: wrap180(down_angle - netAngle) * turn_sign <= TURN_TOLERANCE and STOP_TICKS > 0
                    priority: 1
              - name: Stop Down
                # change STOP_TICKS: both wheels at rest before Drive Down. From a turn's -w/+w the wheels
                # reach the drive speed V 2w/a apart (a = 0.5 m/s2), which turns the robot 2wV/(a * track):
                # 12 deg at V = 250 mm/s, w = 50 (7 at 150) - more than ALIGN_TOL 8, so Drive Down re-aimed
                # every 1.2 s all the way down (design world 3054 at DOWN_SPEED 250 without the stop)
                on entry: |
                  leftWheelSpeed = 0
                  rightWheelSpeed = 0
                  n = 0
                transitions:
                  - target: Drive Down
                    guard: n >= STOP_TICKS
                  - guard: not play
                    priority: -1
                    action: n = n + 1
              - name: Drive Down
                # thesis 3.3.3 Drive Down, at DOWN_SPEED; done when the tilt is gone (climb.yaml)
                on entry: |
                  leftWheelSpeed = DOWN_SPEED
                  rightWheelSpeed = DOWN_SPEED
                  n = 0
                  d0 = netDistance
                  flat = 0
                  ax_f = accelX
                  ay_f = accelY
                transitions:
                  # climb.yaml's FLAT_TICKS, counted only after DOWN_SETTLE ticks: at CLIMB_SPEED the
                  # wheels accelerate downhill for ~13 ticks and their specific force cancels part of
                  # the tilt (a 9 deg ramp read as flat: Done on the ramp)
                  - target: Done
                    guard: not retreat and not hill_detected(accelX, accelY) and n >= DOWN_SETTLE and flat + 1 >= FLAT_TICKS
                    priority: 6
                  # change GIVE_UP: off a dead end: remember its foot (the position where the climb began,
                  # the last two kept), mark the cell toward it, and let the grid choose a heading away
                  - target: Turn
                    guard: retreat and not hill_detected(accelX, accelY) and n >= DOWN_SETTLE and flat + 1 >= FLAT_TICKS
                    priority: 6
                    action: |
                      if decoys % 2 == 0:
                          dx1 = x
                          dy1 = y
                      else:
                          dx2 = x
                          dy2 = y
                      decoys = decoys + 1
                      retreat = False
                      blocked = wrap180(up_angle)
                      mark_obstacle(x, y, blocked)
                      target = choose_heading(x, y, blocked)
                      turn_sign = turn_direction(target, netAngle)
                      tilt = 0
                  # side edges as in Drive Up (change SIDE_STEP); a front cliff going down is an edge too
                  - target: Down Avoid Backup
                    guard: cliffLeft or cliffFrontLeft
                    priority: 5
                    action: |
                      avoid_sign = -1
                      d0 = netDistance
                      avoid_turn = AVOID_TURN
                      avoid_drive = AVOID_DRIVE
                      if SIDE_STEP:
                          avoid_turn = EDGE_TURN
                          avoid_drive = EDGE_DRIVE
                          prefer = -1
                  - target: Down Avoid Backup
                    guard: cliffRight or cliffFrontRight
                    priority: 4
                    action: |
                      avoid_sign = 1
                      d0 = netDistance
                      avoid_turn = AVOID_TURN
                      avoid_drive = AVOID_DRIVE
                      if SIDE_STEP:
                          avoid_turn = EDGE_TURN
                          avoid_drive = EDGE_DRIVE
                          prefer = 1
                  - target: Down Avoid Backup
                    guard: bumpLeft or bumpRight
                    priority: 3
                    action: |
                      if AVOID_GROW == 0 or esc == 0:
                          avoid_sign = 1
                          if bumpLeft:
                              avoid_sign = -1
                      if AVOID_CLIFFS and prefer != 0:
                          avoid_sign = prefer
                      d0 = netDistance
                      avoid_turn = AVOID_TURN
                      avoid_drive = AVOID_DRIVE + AVOID_GROW * esc
                      esc = min(esc + 1, 5)
                  # change REALIGN: down the fall line, the downhill direction is atan2(-accelY, -accelX)
                  - target: Turn Down
                    guard: REALIGN and n >= ALIGN_SETTLE and hill_detected(ax_f, ay_f) and abs(math.degrees(math.atan2(-ay_f, -ax_f))) > ALIGN_TOL
                    priority: 2
                    action: |
                      down_angle = wrap180(netAngle + math.degrees(math.atan2(-ay_f, -ax_f)))
                      turn_sign = turn_direction(down_angle, netAngle)
                  - guard: not play and not hill_detected(accelX, accelY)
                    priority: -1
                    action: |
                      flat = flat + 1
                      n = n + 1
                      ax_f = ax_f + ACCEL_FILTER * (accelX - ax_f)
                      ay_f = ay_f + ACCEL_FILTER * (accelY - ay_f)
                      if esc > 0 and abs(netDistance - d0) >= AVOID_CLEAR:
                          esc = 0
                  - guard: not play and hill_detected(accelX, accelY)
                    priority: -1
                    action: |
                      flat = 0
                      n = n + 1
                      ax_f = ax_f + ACCEL_FILTER * (accelX - ax_f)
                      ay_f = ay_f + ACCEL_FILTER * (accelY - ay_f)
                      if esc > 0 and abs(netDistance - d0) >= AVOID_CLEAR:
                          esc = 0
              - name: Down Avoid Backup
                on entry: |
                  leftWheelSpeed = -CLIMB_SPEED
                  rightWheelSpeed = -CLIMB_SPEED
                  stall = 0
                  last_d = netDistance
                transitions:
                  - target: Down Avoid Turn
                    guard: abs(netDistance - d0) >= BACKUP_DISTANCE or (STALL_TICKS > 0 and stall >= STALL_TICKS)
                    action: a0 = netAngle
                  # change STALL_TICKS: a back-up blocked from behind (no odometry change) ends
                  # anyway; otherwise the robot pushes backwards for ever ('stuck', design world 92)
                  - guard: not play and netDistance == last_d
                    priority: -1
                    action: stall = stall + 1
                  - guard: not play and netDistance != last_d
                    priority: -1
                    action: |
                      stall = 0
                      last_d = netDistance
              - name: Down Avoid Turn
                on entry: |
                  leftWheelSpeed = -avoid_sign * CLIMB_TURN_SPEED
                  rightWheelSpeed = avoid_sign * CLIMB_TURN_SPEED
                transitions:
                  - target: Down Avoid Drive
                    guard: abs(wrap180(netAngle - a0)) >= avoid_turn
                    action: d0 = netDistance
              - name: Down Avoid Drive
                on entry: |
                  leftWheelSpeed = CLIMB_SPEED
                  rightWheelSpeed = CLIMB_SPEED
                transitions:
                  - target: Down Avoid Backup
                    guard: AVOID_CLIFFS and (cliffLeft or cliffFrontLeft)
                    priority: 3
                    action: |
                      avoid_sign = -1
                      prefer = -1
                      d0 = netDistance
                      avoid_turn = AVOID_TURN
                      avoid_drive = EDGE_DRIVE
                  - target: Down Avoid Backup
                    guard: AVOID_CLIFFS and (cliffRight or cliffFrontRight)
                    priority: 2
                    action: |
                      avoid_sign = 1
                      prefer = 1
                      d0 = netDistance
                      avoid_turn = AVOID_TURN
                      avoid_drive = EDGE_DRIVE
                  - target: Down Avoid Backup
                    guard: AVOID_CLIFFS and (bumpLeft or bumpRight)
                    priority: 1
                    action: |
                      if AVOID_GROW == 0:
                          avoid_sign = -avoid_sign
                      if prefer != 0:
                          avoid_sign = prefer
                      d0 = netDistance
                      avoid_turn = AVOID_TURN
                      avoid_drive = AVOID_DRIVE + AVOID_GROW * esc
                      esc = min(esc + 1, 5)
                  - target: Turn Down
                    guard: abs(netDistance - d0) >= avoid_drive
                    action: turn_sign = turn_direction(down_angle, netAngle)
              - name: Done
                # thesis 3.3.3: the final state, wheels stopped
                type: final
                on entry: |
                  leftWheelSpeed = 0
                  rightWheelSpeed = 0

# The whole controller: the lab template's play/pause around the thesis's search and climb machines.
#
# Pause (SPEC §2, thesis 2.1): the controller starts paused; a press of the play button toggles pause;
# resuming returns to exactly the state it was in (deep history). The button is a level held for several
# ticks, so each mode waits for the release before the next press counts (one press = one toggle).
# sismic is inner-first: the Run -> Paused transition only fires on a tick where no state inside Run
# fires one. Every mission state waits for a sensor condition, so a press pauses the robot on the tick it
# is seen, or one tick later when a mission transition happens on that very tick (the lab template checks
# pause first: never later). Resuming happens when the button is released (the template: on the press).
# The generated C implements exactly these semantics.
statechart:
  name: Hill climbing controller
  description: >
    Play/pause with deep history around Search (thesis 3.2, Figure 3.6) then Climb (thesis 3.3, Figure 3.7).
  root state:
    name: Controller
    initial: Paused
    contract:
      - always: -500 <= leftWheelSpeed <= 500 and -500 <= rightWheelSpeed <= 500
    states:
      - name: Paused
        # lab template: the robot starts paused (waiting for a press) and stands still while paused
        initial: Paused Ready
        on entry: |
          leftWheelSpeed = 0
          rightWheelSpeed = 0
        contract:
          - always: leftWheelSpeed == 0 and rightWheelSpeed == 0
        states:
          - name: Paused Held
            # the press that paused is still held
            transitions:
              - target: Paused Ready
                guard: not play
          - name: Paused Ready
            transitions:
              # a new press resumes (after its release, in Resuming)
              - target: Resuming
                guard: play
      - name: Resuming
        on entry: |
          leftWheelSpeed = 0
          rightWheelSpeed = 0
        transitions:
          # back to exactly where the mission was (deep history)
          - target: Run History
            guard: not play
      - name: Run
        initial: Search
        transitions:
          # a press pauses (inner-first: only when no mission transition fires on this tick); the
          # press is still held, so the pause starts in Paused Held
          - target: Paused Held
            guard: play
        states:
          - name: Run History
            type: deep history
            memory: Search
          - name: Search
            include: search.yaml
            transitions:
              # thesis 3.2.4: Climb Hill enters the climb machine
              - target: Climb
                guard: active('Climb Hill')
          - name: Climb
            include: climb.yaml

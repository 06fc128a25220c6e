btstudio: tree/1
name: example_patrol
description: |
  A patrol written with built-in nodes only, for dry runs (btstudio trace) and as a
  starting point: Mock leaves stand in for the fish conditions and actions.
root:
  id: root
  type: PrioritySelector
  name: Patrol or rest
  params:
    mode: reevaluate
  children:
    - id: flee
      type: Sequence
      name: Flee when threatened
      children:
        - id: threatened
          type: Mock
          params:
            statuses: [FAILED, FAILED, FAILED, SUCCESS, FAILED]
            by: tick
        - id: dash_away
          type: Mock
          params:
            statuses: [RUNNING, SUCCESS]
    - id: patrol_gate
      type: Cooldown
      params:
        period: 0.5
      children:
        - id: patrol
          type: Loop
          name: Patrol the waypoints
          params:
            count: 2
          children:
            - id: pick_waypoint
              type: RandomSelector
              params:
                weights: [2.0, 1.0]
              children:
                - id: to_plants
                  type: Mock
                  params:
                    statuses: [RUNNING, SUCCESS]
                - id: to_rocks
                  type: Mock
                  params:
                    statuses: [RUNNING, RUNNING, SUCCESS]
            - id: look_around
              type: Retry
              params:
                attempts: 2
              children:
                - id: scan
                  type: Mock
                  params:
                    statuses: [FAILED, SUCCESS]
    - id: rest
      type: ForceStatus
      params:
        status: SUCCESS
      children:
        - id: hover
          type: Mock
          params:
            statuses: [RUNNING, SUCCESS]
steering:
  cruise:
    combiner: running_sum
    doc: calm patrol swimming
    behaviours:
      - type: containment
        weight: 1.0
      - type: wander
        weight: 0.4

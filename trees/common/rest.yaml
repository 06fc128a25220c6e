btstudio: tree/1
name: rest
description: >-
  Rest: at rest time or when tired, find the way to the species' rest place and rest levelled
  there.
root:
  id: rest
  type: Sequence
  name: Rest
  children:
    - id: needs_rest
      type: PrioritySelector
      name: Rest time or tired?
      children:
        - id: rest_time
          type: IsRestTime
          name: Rest time?
        - id: tired
          type: IsTired
          name: Tired?
    - id: go_to_rest_place
      type: GoToRestPlace
      name: Go to rest place
      params:
        profile: go_rest
    - id: rest_levelled
      type: Rest
      name: Rest levelled
      params:
        profile: rest
steering:
  go_rest:
    doc: follow the navigation field to the rest place
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 0.8
        accumulator: 0.8
      - type: seek
        weight: 2.5
        accumulator: 0.8
        slowing_radius: 0.03
      - type: separation
        weight: 0.5
        accumulator: 0.3
        radius: 0.03
        fov_deg: 300
  rest:
    doc: >-
      creep on the rest spot along a level heading shared with resting mates (Rest sets it)
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.8
      - type: separation
        weight: 0.6
        accumulator: 0.3
        radius: 0.025
        fov_deg: 300
      - type: seek
        weight: 1.0
        accumulator: 0.5
        slowing_radius: 0.04
      - type: alignment
        weight: 0.5
        accumulator: 0.3
        radius: 0.15
        fov_deg: 360
      - type: balance
        weight: 0.2
        accumulator: 0.5
        gain: 0.5

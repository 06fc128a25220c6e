btstudio: tree/1
name: roam
description: 'Roam alone: wander about the tank or pause for a while, at random.'
root:
  id: solo_roam
  type: RandomSelector
  name: Roam or pause
  params:
    weights: [0.75, 0.25]
  children:
    - id: wander_about
      type: Wander
      name: Wander
      params:
        profile: wander
    - id: pause
      type: Pause
      name: Pause
      params:
        profile: pause
        min_duration: 2.0
        max_duration: 6.0
steering:
  pause:
    doc: hang still (the action's low speed factor lets drag stop the fish)
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.8
      - type: level
        weight: 0.5
        accumulator: 0.3
      - type: balance
        weight: 0.3
        accumulator: 0.5
  wander:
    doc: roam the tank, in the band, apart from others
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.8
      - type: separation
        weight: 0.8
        accumulator: 0.3
        radius: 0.04
        fov_deg: 300
      - type: level
        weight: 1.0
        accumulator: 0.4
        falloff: 0.03
      - type: wander
        weight: 0.5
        accumulator: 0.5
        vertical: 0.15
        provenance_bias: 0.3

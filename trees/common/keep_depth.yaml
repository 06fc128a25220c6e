btstudio: tree/1
name: keep_depth
description: 'Keep the depth band: swim back into the species'' band when outside it.'
root:
  id: depth
  type: Sequence
  name: Keep depth band
  children:
    - id: outside_band
      type: IsOutsideDepthBand
      name: Outside band?
    - id: back_to_band
      type: KeepDepthBand
      name: Back to band
      params:
        profile: depth
steering:
  depth:
    doc: swim back into the species' depth band, keeping in step with neighbours
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.8
      - type: separation
        weight: 1.0
        accumulator: 0.3
        radius: 0.035
        fov_deg: 300
      - type: seek
        weight: 0.6
        accumulator: 0.6
      - type: alignment
        weight: 1.0
        accumulator: 0.3
        radius: 0.15
        fov_deg: 300
      - type: cohesion
        weight: 0.4
        accumulator: 0.2
        radius: 0.3
        fov_deg: 300

btstudio: tree/1
name: flee
description: >-
  Flee: when panicking, flee from the threat (panic interrupts everything above it).
root:
  id: flee
  type: Sequence
  name: Flee
  children:
    - id: panic_check
      type: IsPanicking
      name: Panicking?
    - id: flee_threat
      type: Flee
      name: Flee from threat
      params:
        profile: flee
steering:
  flee:
    doc: raw flight from the threat; keep clear of glass and decoration
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.6
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.9
      - type: flee
        weight: 3.0
        accumulator: 1.0
      - type: separation
        weight: 0.5
        accumulator: 0.3
        radius: 0.03
        fov_deg: 300

btstudio: species/1
name: bristlenose_pleco
display_name: Bristlenose pleco
description: >-
  Nocturnal armoured catfish: hides in a crevice or in the shade all day and grazes the
  bottom and decoration at night.
tree: peaceful_fish
physics: {body_length: 0.11, mass: 0.012, max_speed: 0.08, max_force: 0.006, radius: 0.018}
depth_band: [0, 30]
schedule: {active: [19.5, 6.5]}
rest: {kind: crevice}
needs:
  hunger_rate: 0.003
  pellet_satiation: 0.2
  stress_gain: 1.0
  stress_decay: 0.05
  fatigue_rate: 0.001
  sleepiness_rate: 0.06
  recovery_rate: 0.01
  tired_threshold: 0.6
  rested_threshold: 0.2
feeding: {interest_radius: 0.5, min_hunger: 0.3, radius_exponent: 1.0, bite_distance: 0.4}
panic: {threshold: 0.35, stress_sensitivity: 0.8, reach: 0.35}
schooling: {schools: false}
rivalry: {territorial: false, strength: 2.0}
spine: {segments: 6, strouhal: 0.25, tail_amplitude: 0.18, stiffness: 0.35}
fins: {}
appearance: {plan: catfish}

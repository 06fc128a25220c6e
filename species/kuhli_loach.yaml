btstudio: species/1
name: kuhli_loach
display_name: Kuhli loach
description: >-
  Eel-like bottom dweller that keeps to the lowest band of the tank, forages over the
  sand and rests in rock crevices.
tree: peaceful_fish
physics: {body_length: 0.08, mass: 0.002, max_speed: 0.10, max_force: 0.0016, radius: 0.008}
depth_band: [0, 15]
schedule: {active: [6, 22]}
rest: {kind: crevice}
needs:
  hunger_rate: 0.005
  pellet_satiation: 0.25
  stress_gain: 1.5
  stress_decay: 0.08
  fatigue_rate: 0.0015
  sleepiness_rate: 0.04
  recovery_rate: 0.015
  tired_threshold: 0.75
  rested_threshold: 0.2
feeding: {interest_radius: 0.6, min_hunger: 0.2, radius_exponent: 1.2, bite_distance: 0.4}
panic: {threshold: 0.3, stress_sensitivity: 1.0, reach: 0.4}
schooling: {schools: false}
rivalry: {territorial: false, strength: 0.6}
spine: {segments: 10, strouhal: 0.35, tail_amplitude: 0.3, tail_gain: 4, stiffness: 0.05,
        wave_lag: 1.2}
fins: {}
appearance: {plan: loach, height: 0.12, width: 0.09}

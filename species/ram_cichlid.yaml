btstudio: species/1
name: ram_cichlid
display_name: Ram cichlid
description: >-
  Territorial dwarf cichlid of the lower and middle water. Chases rivals of its own kind
  off with feint attacks and short pursuits, unless it is tired or the weaker one.
tree: territorial_fish
# Literature (Mikrogeophagus ramirezi): 5-7 cm total length (FishBase; Baensch Aquarium
# Atlas vol. 1); a day-active dwarf cichlid of the lower water that lives in pairs,
# defends a small territory near the bottom against its own kind and spawns on a flat
# stone which the pair cleans first (courtship: lateral display with spread fins,
# tail-beating side by side). Here: 6 cm, band 5-40 %, active 7-21 h, cruise
# 0.14 m/s = 2.3 BL/s.
# Speed: small fishes sustain a few body lengths per second (about 2-5 BL/s) and
# burst to about 10 BL/s (Bainbridge 1958; Videler, Fish Swimming, 1993).
physics: {body_length: 0.06, mass: 0.004, max_speed: 0.14, max_force: 0.004, radius: 0.014}
depth_band: [5, 40]
schedule: {active: [7, 21]}
rest: {kind: shade}
needs:
  hunger_rate: 0.004
  pellet_satiation: 0.25
  stress_gain: 1.2
  stress_decay: 0.08
  fatigue_rate: 0.002
  sleepiness_rate: 0.05
  recovery_rate: 0.015
  tired_threshold: 0.7
  rested_threshold: 0.2
feeding: {interest_radius: 0.9, min_hunger: 0.2, radius_exponent: 0.6, bite_distance: 0.5,
          flakes: 0.7, pellets: 1.0, food_low: 0, food_high: 80, boldness: 0.8}  # ground picker
panic: {threshold: 0.3, stress_sensitivity: 0.8, reach: 0.4}
schooling: {schools: false}
rivalry: {territorial: true, rival_radius: 0.18, strength: 1.0, strength_spread: 0.35,
          aggression: 0.4, max_fatigue: 0.6, territory_radius: 0.28, pairs: true}
spine: {segments: 7, strouhal: 0.3, tail_amplitude: 0.2, stiffness: 0.25}
fins: {}
appearance: {plan: cichlid}

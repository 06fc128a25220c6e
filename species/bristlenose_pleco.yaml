btstudio: species/1
name: bristlenose_pleco
display_name: Bristlenose pleco
description: >-
  Nocturnal armoured catfish: hides in a crevice or in the shade all day and grazes the
  bottom and decoration at night.
tree: peaceful_fish
# Literature (Ancistrus sp., the aquarium bristlenose): adults 10-15 cm total length
# (Baensch Aquarium Atlas; FishBase for the genus' common species); crepuscular and
# nocturnal, hides in caves and under roots by day and grazes algae and biofilm on the
# bottom, wood and glass at night. Here: 11 cm, band 0-30 %, active 19:30-6:30,
# cruise 0.08 m/s = 0.7 BL/s (an armoured, slow bottom fish).
# Speed: small fishes sustain a few body lengths per second (about 2-5 BL/s) and
# burst to about 10 BL/s (Bainbridge 1958; Videler, Fish Swimming, 1993).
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
feeding: {interest_radius: 0.6, min_hunger: 0.25, radius_exponent: 0.7, bite_distance: 0.4,
          flakes: 0.3, pellets: 1.0, food_low: 0, food_high: 8, boldness: 0.7}  # ground only
panic: {threshold: 0.35, stress_sensitivity: 0.8, reach: 0.35}
schooling: {schools: false}
rivalry: {territorial: false, strength: 2.0}
spine: {segments: 6, strouhal: 0.25, tail_amplitude: 0.18, stiffness: 0.35}
fins: {}
appearance: {plan: catfish}

btstudio: species/1
name: neon_tetra
display_name: Neon tetra
description: >-
  Small schooling characin of the upper and middle water. Swims in tight, parallel
  schools, rests among plants at night with a common heading, and is quick to panic.
tree: schooling_fish
# Literature (Paracheirodon innesi): FishBase gives a maximum of 2.2 cm standard length
# (about 3-4 cm total length in the aquarium, Baensch Aquarium Atlas vol. 1: up to 4 cm);
# a day-active schooling fish of the middle and upper water, resting among plants at night.
# Here: 3.5 cm total length, band 40-90 %, active 7:30-20:30 (the clock's day is 7-19 h),
# cruise 0.16 m/s = 4.6 BL/s (a quick darter).
# Speed: small fishes sustain a few body lengths per second (about 2-5 BL/s) and
# burst to about 10 BL/s (Bainbridge 1958; Videler, Fish Swimming, 1993).
physics: {body_length: 0.035, mass: 0.0006, max_speed: 0.16, max_force: 0.00072, radius: 0.007}
depth_band: [40, 90]
schedule: {active: [7.5, 20.5]}
rest: {kind: plants}
needs:
  hunger_rate: 0.004
  pellet_satiation: 0.3
  stress_gain: 2.5
  stress_decay: 0.1
  fatigue_rate: 0.002
  sleepiness_rate: 0.05
  recovery_rate: 0.02
  tired_threshold: 0.75
  rested_threshold: 0.2
feeding: {interest_radius: 0.8, min_hunger: 0.2, radius_exponent: 0.6, bite_distance: 0.6,
          school_leave_hunger: 0.45, flakes: 1.0, pellets: 0.8, food_low: 30, food_high: 100,
          boldness: 0.3}  # surface / mid-water feeder: flakes, pellets caught as they sink
panic: {threshold: 0.25, stress_sensitivity: 1.2, reach: 0.45}
schooling: {schools: true, lost_radius: 0.22, min_neighbours: 1, rest_aligned: true}
rivalry: {territorial: false, rival_radius: 0.05, strength: 0.3, aggression: 0.1}
spine: {segments: 7, strouhal: 0.3, tail_amplitude: 0.22, stiffness: 0.15}
fins: {}
appearance: {plan: tetra}

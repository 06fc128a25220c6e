btstudio: species/1
name: dwarf_gourami
display_name: Dwarf gourami
description: >-
  Calm labyrinth fish of the upper water that roams slowly, pauses often under the
  surface and rests in the plants at night.
tree: peaceful_fish
# Literature (Trichogaster lalius, formerly Colisa lalia): FishBase gives a maximum of
# 8.8 cm standard length; in the aquarium males reach 5-6 cm, females stay smaller
# (Baensch Aquarium Atlas vol. 1); a day-active labyrinth fish of the upper water that
# breathes air at the surface and shelters in plants. Here: 7 cm (a large male, inside
# FishBase's range), band 60-100 %, active 8-20 h, cruise 0.10 m/s = 1.4 BL/s (slow,
# deliberate swimmer).
# Speed: small fishes sustain a few body lengths per second (about 2-5 BL/s) and
# burst to about 10 BL/s (Bainbridge 1958; Videler, Fish Swimming, 1993).
physics: {body_length: 0.07, mass: 0.005, max_speed: 0.10, max_force: 0.0035, radius: 0.016}
depth_band: [60, 100]
schedule: {active: [8, 20]}
rest: {kind: plants}
needs:
  hunger_rate: 0.0035
  pellet_satiation: 0.25
  stress_gain: 1.5
  stress_decay: 0.08
  fatigue_rate: 0.002
  sleepiness_rate: 0.05
  recovery_rate: 0.015
  tired_threshold: 0.7
  rested_threshold: 0.2
feeding: {interest_radius: 0.8, min_hunger: 0.2, radius_exponent: 0.6, bite_distance: 0.5,
          flakes: 1.0, pellets: 0.5, food_low: 35, food_high: 100, boldness: 0.6}  # surface feeder
panic: {threshold: 0.3, stress_sensitivity: 1.0, reach: 0.4}
schooling: {schools: false}
rivalry: {territorial: false, strength: 1.2}
spine: {segments: 6, strouhal: 0.25, tail_amplitude: 0.18, stiffness: 0.3}
fins: {}
appearance: {plan: livebearer, height: 0.4, back: [0.2, 0.45, 0.85], belly: [0.95, 0.45, 0.25]}

btstudio: species/1
name: kuhli_loach
display_name: Kuhli loach
description: >-
  Eel-like bottom dweller that keeps to the lowest band of the tank, forages over the
  sand at night and hides in rock crevices by day.
tree: peaceful_fish
# Literature (Pangio kuhlii and its look-alikes): up to about 10-12 cm total length
# (FishBase; Baensch Aquarium Atlas vol. 1), usually 8-10 cm in the aquarium; a strictly
# nocturnal bottom dweller that hides in the substrate, under roots and in crevices by
# day - the thesis' own example of a fish that is active only at night (2.2.1,
# 'Dornaugen'). Here: 8 cm, band 0-15 %, active 19-7 h (dusk to dawn of the clock's
# day), cruise 0.10 m/s = 1.25 BL/s (an eel-like crawler, slow).
# Speed: small fishes sustain a few body lengths per second (about 2-5 BL/s) and
# burst to about 10 BL/s (Bainbridge 1958; Videler, Fish Swimming, 1993).
physics: {body_length: 0.08, mass: 0.002, max_speed: 0.10, max_force: 0.0016, radius: 0.008}
depth_band: [0, 15]
schedule: {active: [19, 7]}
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
feeding: {interest_radius: 0.7, min_hunger: 0.15, radius_exponent: 0.6, bite_distance: 0.4,
          flakes: 0.4, pellets: 1.0, food_low: 0, food_high: 8, boldness: 0.2}  # ground only, shy
panic: {threshold: 0.3, stress_sensitivity: 1.0, reach: 0.4}
schooling: {schools: false}
rivalry: {territorial: false, strength: 0.6}
spine: {segments: 10, strouhal: 0.35, tail_amplitude: 0.3, tail_gain: 4, stiffness: 0.05,
        wave_lag: 1.2}
fins: {}
appearance: {plan: loach, height: 0.12, width: 0.09}

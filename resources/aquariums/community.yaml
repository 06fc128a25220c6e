btstudio: aquarium/1
name: community
description: >-
  A planted 1.2 m community tank: a tetra school in the upper and middle water, kuhli
  loaches on the bottom, nocturnal bristlenose plecos, two pairs of territorial rams and
  dwarf gouramis near the surface. Rocks with a crevice on the left, a root across the
  middle, plant thickets along the back wall, a flat stone on the sand in front of the
  root (the first ram pair's territory and spawning stone). Front glass at z = depth (0.45 m).
seed: 7
dt: 0.0333333333
tank: {width: 1.2, height: 0.5, depth: 0.45}
clock: {day_length: 1440, start_hour: 9}
decoration:
  - id: rock_left
    kind: rock
    spheres:
      - {at: [0.22, 0.03, 0.16], radius: 0.08}
      - {at: [0.33, 0.02, 0.13], radius: 0.06}
      - {at: [0.26, 0.10, 0.12], radius: 0.045}
  - id: rock_pebble
    kind: rock
    spheres:
      - {at: [0.92, 0.015, 0.30], radius: 0.04}
  - id: root_middle
    kind: root
    spheres:
      - {at: [0.48, 0.03, 0.12], radius: 0.03}
      - {at: [0.53, 0.06, 0.15], radius: 0.026}
      - {at: [0.58, 0.09, 0.18], radius: 0.024}
      - {at: [0.63, 0.12, 0.20], radius: 0.022}
      - {at: [0.68, 0.15, 0.21], radius: 0.02}
  - id: plants_back_left
    kind: plant
    spheres:  # a thicket filling the corner: no pocket between plants and glass
      - {at: [0.035, 0.035, 0.035], radius: 0.05}
      - {at: [0.035, 0.080, 0.035], radius: 0.048}
      - {at: [0.035, 0.125, 0.035], radius: 0.046}
      - {at: [0.035, 0.170, 0.035], radius: 0.044}
      - {at: [0.035, 0.215, 0.035], radius: 0.042}
      - {at: [0.035, 0.260, 0.035], radius: 0.04}
      - {at: [0.035, 0.305, 0.035], radius: 0.038}
  - id: plants_back_right
    kind: plant
    spheres:  # the same in the right corner
      - {at: [1.165, 0.035, 0.035], radius: 0.05}
      - {at: [1.165, 0.080, 0.035], radius: 0.048}
      - {at: [1.165, 0.125, 0.035], radius: 0.046}
      - {at: [1.165, 0.170, 0.035], radius: 0.044}
      - {at: [1.165, 0.215, 0.035], radius: 0.042}
      - {at: [1.165, 0.260, 0.035], radius: 0.04}
      - {at: [1.165, 0.305, 0.035], radius: 0.038}
      - {at: [1.165, 0.350, 0.035], radius: 0.036}
  - id: plants_back_middle
    kind: plant
    spheres:
      - {at: [0.82, 0.04, 0.06], radius: 0.035}
      - {at: [0.82, 0.11, 0.06], radius: 0.03}
      - {at: [0.83, 0.17, 0.06], radius: 0.025}
  - id: flat_stone
    kind: rock
    spheres:  # a low slab on the sand: four spheres sunk to their centres
      - {at: [0.395, 0.004, 0.33], radius: 0.024}
      - {at: [0.425, 0.004, 0.342], radius: 0.026}
      - {at: [0.455, 0.004, 0.325], radius: 0.024}
      - {at: [0.428, 0.004, 0.312], radius: 0.022}
rest_places:
  - {id: crevice_rock, kind: crevice, at: [0.27, 0.02, 0.045], radius: 0.03}  # behind the rock
  - {id: crevice_root, kind: crevice, at: [0.52, 0.012, 0.20], radius: 0.03}
  - {id: thicket_left, kind: plants, at: [0.12, 0.18, 0.10], radius: 0.05}
  - {id: thicket_right, kind: plants, at: [1.07, 0.25, 0.10], radius: 0.05}
  - {id: sand_front, kind: bottom, at: [0.70, 0.01, 0.36], radius: 0.08}
  - {id: sand_right, kind: bottom, at: [1.00, 0.01, 0.22], radius: 0.06}
  - {id: shade_root, kind: shade, at: [0.62, 0.05, 0.26], radius: 0.05}
  - {id: surface_right, kind: surface, at: [0.95, 0.47, 0.20], radius: 0.08}
  - {id: stone_top, kind: stone, at: [0.425, 0.03, 0.33], radius: 0.03}  # the rams' spawning stone
population:
  - {species: neon_tetra, count: 20}
  - {species: kuhli_loach, count: 6}
  - {species: bristlenose_pleco, count: 2}
  - {species: ram_cichlid, count: 4}
  - {species: dwarf_gourami, count: 3}

btstudio: scenario/1
name: schooling
description: Well-fed, rested neon tetras swim as a polarized school.
aquarium: ../aquariums/community.yaml
fish: {neon_tetra: 20, kuhli_loach: 0, bristlenose_pleco: 0, ram_cichlid: 0, dwarf_gourami: 0}
needs: {neon_tetra: {hunger: 0.1, fatigue: 0.1}}
seconds: 60
seeds: 20
expect:
  # over 20 seeds 0.54-0.9 in the second half minute; swimming without flocking gives
  # 0.1-0.2
  - {name: the school is polarized, species: neon_tetra, metric: polarization, at_least: 0.5,
     from: 30}
  - {name: tetras keep together, species: neon_tetra, metric: nnd_body_lengths, at_most: 4,
     from: 30}

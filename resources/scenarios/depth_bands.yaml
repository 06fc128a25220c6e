btstudio: scenario/1
name: depth bands
description: Each species keeps to its depth band (loaches at the bottom, gouramis high).
aquarium: ../aquariums/community.yaml
needs: {kuhli_loach: {hunger: 0.1, fatigue: 0.1}, dwarf_gourami: {hunger: 0.1, fatigue: 0.1},
        neon_tetra: {hunger: 0.1, fatigue: 0.1}}
seconds: 60
seeds: 20
expect:
  # over 20 seeds the loaches spend 92-100 % of the minute in their bottom band (they
  # leave it briefly to flee or feed); without band keeping it is far lower
  - {name: loaches at the bottom, species: kuhli_loach, metric: depth_band_share, at_least: 0.9}
  - {name: gouramis high up, species: dwarf_gourami, metric: depth_band_share, at_least: 0.8,
     from: 20}
  - {name: tetras in the upper water, species: neon_tetra, metric: depth_band_share,
     at_least: 0.8, from: 20}

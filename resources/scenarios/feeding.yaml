btstudio: scenario/1
name: feeding
description: >-
  Flakes on the surface and pellets that sink: hungry neon tetras and dwarf gouramis take
  the flakes (and pellets on their way down), kuhli loaches the pellets that reach the
  ground.
aquarium: ../aquariums/community.yaml
fish: {neon_tetra: 12, kuhli_loach: 4, bristlenose_pleco: 0, ram_cichlid: 0, dwarf_gourami: 3}
needs: {neon_tetra: {hunger: 0.8}, dwarf_gourami: {hunger: 0.8}, kuhli_loach: {hunger: 0.8}}
seconds: 40
seeds: 20
events:
  - {time: 2, type: drop_food, point: [0.35, 0.5, 0.22], kind: flakes, count: 16}
  - {time: 4, type: drop_food, point: [1.0, 0.45, 0.3], kind: pellets, count: 30}
expect:
  - {name: tetras eat, species: neon_tetra, metric: food_eaten, at_least: 3, by: 20}
  - {name: tetras go for the food at once, species: neon_tetra, metric: share_in_branch,
     branch: feed, at_least: 0.05, after_event: drop_food, within: 5}
  - {name: gouramis eat, species: dwarf_gourami, metric: food_eaten, at_least: 1, by: 20}
  - {name: loaches eat pellets on the ground, species: kuhli_loach, metric: food_eaten,
     at_least: 1}

btstudio: scenario/1
name: feeding
description: >-
  Hungry neon tetras and dwarf gouramis notice food dropped at the surface and eat it.
aquarium: ../aquariums/community.yaml
fish: {neon_tetra: 12, kuhli_loach: 0, bristlenose_pleco: 0, ram_cichlid: 0, dwarf_gourami: 3}
needs: {neon_tetra: {hunger: 0.8}, dwarf_gourami: {hunger: 0.8}}
seconds: 30
seeds: 20
events:
  - {time: 2, type: drop_food, point: [0.6, 0.48, 0.22], count: 20}
expect:
  - {name: tetras eat, species: neon_tetra, metric: food_eaten, at_least: 3, by: 30}
  - {name: tetras go for the food, species: neon_tetra, metric: share_in_branch, branch: feed,
     at_least: 0.05, after_event: drop_food, within: 10}
  - {name: gouramis eat, species: dwarf_gourami, metric: food_eaten, at_least: 1}

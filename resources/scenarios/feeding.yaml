btstudio: scenario/1
name: feeding
description: Hungry neon tetras notice flakes dropped at the surface and eat them.
aquarium: ../aquariums/community.yaml
needs: {neon_tetra: {hunger: 0.8}}
seconds: 30
seeds: 3
events:
  - {time: 2, type: drop_food, point: [0.6, 0.48, 0.22], count: 20}
expect:
  - {species: neon_tetra, metric: food_eaten, at_least: 3, by: 30}
  - {species: neon_tetra, metric: share_in_branch, branch: feed, at_least: 0.2, after_event: drop_food, within: 10}
  - {all: true, metric: outside_tank, equals: 0}
  - {species: kuhli_loach, metric: depth_band_share, at_least: 0.9}

btstudio: scenario/1
name: night rest
description: >-
  At night the day-active tetras go to the plants and rest there; the nocturnal plecos
  are up and about.
aquarium: ../aquariums/community.yaml
fish: {neon_tetra: 8, kuhli_loach: 0, bristlenose_pleco: 2, ram_cichlid: 0, dwarf_gourami: 0}
start_hour: 1
needs: {neon_tetra: {fatigue: 0.1, hunger: 0.1}, bristlenose_pleco: {fatigue: 0.1, hunger: 0.1}}
seconds: 50
seeds: 20
expect:
  - {name: tetras rest, species: neon_tetra, metric: share_in_branch, branch: rest,
     at_least: 0.9, from: 30}
  - {name: plecos do not rest at night, species: bristlenose_pleco, metric: share_in_branch,
     branch: rest, at_most: 0.05}

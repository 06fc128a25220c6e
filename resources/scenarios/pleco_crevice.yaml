btstudio: scenario/1
name: pleco crevice
description: By day the nocturnal bristlenose plecos hide and rest in the rock crevice.
aquarium: ../aquariums/community.yaml
fish: {neon_tetra: 8, kuhli_loach: 0, bristlenose_pleco: 2, ram_cichlid: 0, dwarf_gourami: 0}
start_hour: 12
needs: {neon_tetra: {fatigue: 0.1, hunger: 0.1}, bristlenose_pleco: {fatigue: 0.1, hunger: 0.1}}
seconds: 40
seeds: 20
expect:
  - {name: plecos rest by day, species: bristlenose_pleco, metric: share_in_branch,
     branch: rest, at_least: 0.95, from: 10}
  - {name: tetras are active, species: neon_tetra, metric: share_in_branch, branch: rest,
     at_most: 0.05}

btstudio: scenario/1
name: tap and flight
description: >-
  A hard knock on the front glass sends the fish near it into flight at once; their
  stress rises and the school calms down again afterwards.
aquarium: ../aquariums/community.yaml
fish: {neon_tetra: 12, kuhli_loach: 0, bristlenose_pleco: 0, ram_cichlid: 0, dwarf_gourami: 0}
seconds: 20
seeds: 20
events:
  - {time: 5, type: tap, point: [0.6, 0.3, 0.45], strength: 2.0}
expect:
  - {name: tetras flee, species: neon_tetra, metric: flee_events, at_least: 3, after_event: tap,
     within: 1}
  - {name: no flight before the tap, species: neon_tetra, metric: share_in_branch, branch: flee,
     at_most: 0, to: 5}
  - {name: stress rises, species: neon_tetra, metric: stress, at_least: 0.05, after_event: tap,
     within: 3}

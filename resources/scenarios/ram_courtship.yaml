btstudio: scenario/1
name: ram courtship
description: >-
  At dawn each ram pair courts: display to the partner, tail-beating side by side, cleaning
  the flat stone of the first pair's territory.
aquarium: ../aquariums/community.yaml
fish: {neon_tetra: 0, kuhli_loach: 0, bristlenose_pleco: 0, ram_cichlid: 4, dwarf_gourami: 0}
needs: {ram_cichlid: {hunger: 0.1, fatigue: 0.1}}
start_hour: 7
seconds: 45
seeds: 20
expect:
  - {name: rams court at dawn, species: ram_cichlid, metric: share_in_branch, branch: courtship,
     at_least: 0.3}

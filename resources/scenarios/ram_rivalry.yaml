btstudio: scenario/1
name: ram rivalry
description: Territorial ram cichlids meet, and the rivalry shows as chases and feints.
aquarium: ../aquariums/community.yaml
fish: {neon_tetra: 0, kuhli_loach: 0, bristlenose_pleco: 0, ram_cichlid: 4, dwarf_gourami: 0}
needs: {ram_cichlid: {hunger: 0.1, fatigue: 0.1}}
seconds: 60
seeds: 20
expect:
  - {name: rams fight, species: ram_cichlid, metric: share_in_branch, branch: fight,
     at_least: 0.05}
  - {name: chases or feints happen, species: ram_cichlid, metric: chases, at_least: 1}

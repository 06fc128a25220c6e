btstudio: scenario/1
name: ram rivalry
description: >-
  Two ram pairs hold territories (the flat stone, a spot on the sand); rams that stray onto
  the other pair's spot are met with a broadside display, and chased or feinted at if they
  stay.
aquarium: ../aquariums/community.yaml
fish: {neon_tetra: 0, kuhli_loach: 0, bristlenose_pleco: 0, ram_cichlid: 4, dwarf_gourami: 0}
needs: {ram_cichlid: {hunger: 0.1, fatigue: 0.1}}
seconds: 60
seeds: 20
expect:
  # measured over seeds 0-19: the fight share is 0.027 at worst and every minute has a
  # display (most intruders leave during it); chases did not happen in every minute (14
  # of 20), so they are no expectation here - tests/fish/test_territory.py checks the
  # escalation itself
  - {name: rams defend their territories, species: ram_cichlid, metric: share_in_branch,
     branch: fight, at_least: 0.02}
  - {name: intruders are met with a display, species: ram_cichlid, metric: displays,
     at_least: 1}

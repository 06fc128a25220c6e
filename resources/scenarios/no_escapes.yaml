btstudio: scenario/1
name: no escapes
description: >-
  The whole community tank for a minute: no fish leaves the water, none swims into the
  decoration, and the numbers stay finite.
aquarium: ../aquariums/community.yaml
seconds: 60
seeds: 20
expect:
  - {all: true, metric: outside_tank, equals: 0}
  - {all: true, metric: obstacle_penetrations, equals: 0}
  - {all: true, metric: nan_count, equals: 0}

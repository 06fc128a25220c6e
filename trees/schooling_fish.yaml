btstudio: tree/1
name: schooling_fish
description: >-
  The neon tetra's tree: the shared Flee, Feed and Rest subtrees (trees/common/), then Wander
  - wait for a lost school, keep the depth band, swim in school or pause, else roam alone.
root:
  id: root
  type: PrioritySelector
  name: Needs
  params:
    mode: reevaluate
  children:
    - id: flee
      type: SubTree
      name: Flee
      params:
        file: common/flee.yaml
    - id: feed
      type: SubTree
      name: Feed
      params:
        file: common/feed.yaml
    - id: rest
      type: SubTree
      name: Rest
      params:
        file: common/rest.yaml
    - id: wander
      type: PrioritySelector
      name: Wander
      params:
        mode: reevaluate
        every: 1.0
      children:
        - id: lost_school
          type: Sequence
          name: Lost school
          children:
            - id: school_lost
              type: HasLostSchool
              name: School lost?
            - id: wait_cooldown
              type: Cooldown
              params:
                period: 10.0
              children:
                - id: wait_for_school
                  type: WaitForSchool
                  name: Wait to be picked up
                  params:
                    profile: wait
        - id: depth
          type: SubTree
          name: Keep depth band
          params:
            file: common/keep_depth.yaml
        - id: roam
          type: PrioritySelector
          name: Roam
          params:
            every: 1.0
          children:
            - id: school_roam
              type: Sequence
              name: School
              children:
                - id: schooling_species
                  type: IsSchooling
                  name: Schooling species?
                - id: school_or_pause
                  type: RandomSelector
                  params:
                    weights: [0.9, 0.1]
                  children:
                    - id: swim_in_school
                      type: School
                      name: Swim in school
                      params:
                        profile: school
                        min_duration: 8.0
                        max_duration: 20.0
                    - id: school_pause
                      type: Pause
                      name: Pause
                      params:
                        profile: pause
                        min_duration: 1.0
                        max_duration: 3.0
            - id: solo_roam
              type: SubTree
              name: Roam or pause
              params:
                file: common/roam.yaml
steering:
  pause:
    doc: hang still (the action's low speed factor lets drag stop the fish)
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.8
      - type: level
        weight: 0.5
        accumulator: 0.3
      - type: balance
        weight: 0.3
        accumulator: 0.5
  wait:
    doc: stop and wait for the school, level, in the band
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.8
      - type: level
        weight: 0.5
        accumulator: 0.3
      - type: balance
        weight: 0.3
        accumulator: 0.5
  school:
    doc: tight parallel school (separation small, cohesion large, alignment tuned)
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.8
      - type: separation
        weight: 1.5
        accumulator: 0.3
        radius: 0.035
        fov_deg: 300
      - type: alignment
        weight: 1.0
        accumulator: 0.3
        radius: 0.15
        fov_deg: 300
      - type: cohesion
        weight: 0.6
        accumulator: 0.2
        radius: 0.3
        fov_deg: 300
      - type: level
        weight: 0.6
        accumulator: 0.3
      - type: wander
        weight: 0.8
        accumulator: 0.5
        rate: 0.05
        vertical: 0.05

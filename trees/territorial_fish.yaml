btstudio: tree/1
name: territorial_fish
description: >-
  The ram cichlid's tree: the shared Flee, Feed and Rest subtrees, then Fight rivals (stronger
  rivals chase or feint, weaker or tired ones keep away), then Wander - keep the depth band,
  roam or pause.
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
    - id: fight
      type: Sequence
      name: Fight rivals
      children:
        - id: rival_close
          type: IsRivalTooClose
          name: Rival too close?
        - id: fight_cooldown
          type: Cooldown
          params:
            period: 3.0
          children:
            - id: fight_or_avoid
              type: PrioritySelector
              name: Fight or avoid
              params:
                every: 0.5
              children:
                - id: attack
                  type: Sequence
                  name: Attack
                  children:
                    - id: fit_to_fight
                      type: IsFitToFight
                      name: Fit to fight?
                    - id: stronger
                      type: IsStrongerThanRival
                      name: Stronger?
                    - id: attack_kind
                      type: RandomSelector
                      name: Feint or chase
                      params:
                        weights: [0.6, 0.4]
                      children:
                        - id: feint
                          type: FeintAttack
                          name: Feint attack
                          params:
                            profile: feint
                        - id: chase
                          type: Chase
                          name: Chase off
                          params:
                            profile: chase
                - id: avoid_fight
                  type: AvoidRival
                  name: Avoid the fight
                  params:
                    profile: evade
    - id: wander
      type: PrioritySelector
      name: Wander
      params:
        mode: reevaluate
        every: 1.0
      children:
        - id: depth
          type: SubTree
          name: Keep depth band
          params:
            file: common/keep_depth.yaml
        - id: roam
          type: SubTree
          name: Roam or pause
          params:
            file: common/roam.yaml
steering:
  chase:
    doc: pursue the rival
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.6
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.9
      - type: pursuit
        weight: 2.5
        accumulator: 1.0
      - type: level
        weight: 0.4
        accumulator: 0.3
  feint:
    doc: a short raw dash at the rival
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.6
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.9
      - type: pursuit
        weight: 3.0
        accumulator: 1.0
        max_prediction: 0.5
  evade:
    doc: keep away from the stronger rival
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.6
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.9
      - type: evade
        weight: 2.5
        accumulator: 1.0
      - type: level
        weight: 0.5
        accumulator: 0.3

btstudio: tree/1
name: territorial_fish
description: >-
  The ram cichlid's tree: the shared Flee, Feed and Rest subtrees, then Defend the territory
  (an intruder on the home spot: display broadside with spread fins, then, if it stays, feint
  or chase it out; weaker or tired fish keep away), then Court at dawn (the pair displays,
  tail-beats side by side and cleans its flat stone), then Wander - keep the depth band, back
  to the territory, roam or pause.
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
      name: Defend the territory
      children:
        - id: rival_close
          type: IsRivalTooClose
          name: Intruder in the territory?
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
                    - id: display
                      type: Display
                      name: Display broadside
                      params:
                        profile: display
                    - id: still_there
                      type: IsRivalTooClose
                      name: Intruder still there?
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
    - id: courtship
      type: Sequence
      name: Court at dawn
      children:
        - id: dawn
          type: IsCourtshipTime
          name: Dawn, partner near?
        - id: court_cooldown
          type: Cooldown
          params:
            period: 8.0
          children:
            - id: court
              type: Sequence
              name: Court the partner
              children:
                - id: court_display
                  type: CourtPartner
                  name: Display to the partner
                  params:
                    profile: court
                - id: tail_beat
                  type: TailBeat
                  name: Tail-beat side by side
                  params:
                    profile: court
                - id: clean_stone
                  type: CleanStone
                  name: Clean the stone
                  params:
                    profile: clean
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
        - id: go_home
          type: Sequence
          name: Back to the territory
          children:
            - id: away_from_home
              type: IsAwayFromHome
              name: Away from home?
              params:
                radius_scale: 1.5
            - id: back_home
              type: GoHome
              name: Go home
              params:
                profile: home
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
      - type: evade
        weight: 3.0
        accumulator: 1.0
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
  display:
    doc: >-
      circle the intruder broadside (Display sets the point), backing off when too close
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.6
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.9
      - type: evade
        weight: 2.0
        accumulator: 1.0
      - type: seek
        weight: 1.5
        accumulator: 0.6
      - type: level
        weight: 0.4
        accumulator: 0.3
  court:
    doc: circle the partner or swim flank to flank with it
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.6
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.9
      - type: seek
        weight: 1.5
        accumulator: 0.7
      - type: level
        weight: 0.3
        accumulator: 0.3
  clean:
    doc: 'hover over the stone, picking at it (no depth band: it is low)'
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.6
      - type: obstacle_avoidance
        weight: 0.5
        accumulator: 0.9
      - type: seek
        weight: 2.0
        accumulator: 0.7
        slowing_radius: 0.03
  home:
    doc: swim back to the territory
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.6
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.9
      - type: seek
        weight: 1.2
        accumulator: 0.6
      - type: separation
        weight: 0.5
        accumulator: 0.3
        radius: 0.03
        fov_deg: 300
      - type: level
        weight: 0.8
        accumulator: 0.4
        falloff: 0.03

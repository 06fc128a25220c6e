btstudio: tree/1
name: community_fish
description: >-
  The thesis's fish tree (fig. 6.11-6.12): a re-evaluating priority selector over the needs,
  highest first - Flee (panic interrupts everything), Feed (food worth the distance, guarded
  every tick), Rest (rest time or tired: find the way to a rest place, rest levelled), Fight
  (an intruder in the territory: display broadside, then, if it stays, feint or chase it out;
  weaker or tired fish keep away), Courtship (beyond the thesis: a pair at dawn displays,
  tail-beats side by side and cleans its stone), Wander (wait for a lost school, keep the
  depth band, back to the territory, school or roam, pause). Below the panic guard, Wander,
  Roam and Fight-or-avoid re-plan at intervals (`every`), resuming the running action in between.
root:
  id: root
  type: PrioritySelector
  name: Needs
  params:
    mode: reevaluate
  children:
    - id: flee
      type: Sequence
      name: Flee
      children:
        - id: panic_check
          type: IsPanicking
          name: Panicking?
        - id: flee_threat
          type: Flee
          name: Flee from threat
          params:
            profile: flee
    - id: feed
      type: Sequence
      name: Feed
      children:
        - id: food_worth_it
          type: IsFoodInterestingEnough
          name: Food worth it?
        - id: feeding
          type: Concurrent
          name: Feeding (guarded)
          children:
            - id: food_still_worth_it
              type: IsFoodInterestingEnough
              name: Still worth it?
            - id: swim_and_eat
              type: Sequence
              name: Swim and eat
              children:
                - id: swim_to_food
                  type: SwimToFood
                  name: Swim to food
                  params:
                    profile: feed
                - id: eat
                  type: Eat
                  name: Eat
                  params:
                    profile: feed
    - id: rest
      type: Sequence
      name: Rest
      children:
        - id: needs_rest
          type: PrioritySelector
          name: Rest time or tired?
          children:
            - id: rest_time
              type: IsRestTime
              name: Rest time?
            - id: tired
              type: IsTired
              name: Tired?
        - id: go_to_rest_place
          type: GoToRestPlace
          name: Go to rest place
          params:
            profile: go_rest
        - id: rest_levelled
          type: Rest
          name: Rest levelled
          params:
            profile: rest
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
          type: Sequence
          name: Keep depth band
          children:
            - id: outside_band
              type: IsOutsideDepthBand
              name: Outside band?
            - id: back_to_band
              type: KeepDepthBand
              name: Back to band
              params:
                profile: depth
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
              type: RandomSelector
              name: Roam or pause
              params:
                weights: [0.75, 0.25]
              children:
                - id: wander_about
                  type: Wander
                  name: Wander
                  params:
                    profile: wander
                - id: pause
                  type: Pause
                  name: Pause
                  params:
                    profile: pause
                    min_duration: 2.0
                    max_duration: 6.0
steering:
  flee:
    doc: raw flight from the threat; keep clear of glass and decoration
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.6
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.9
      - type: flee
        weight: 3.0
        accumulator: 1.0
      - type: separation
        weight: 0.5
        accumulator: 0.3
        radius: 0.03
        fov_deg: 300
  feed:
    doc: go straight for the pellet, arriving gently
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.8
      - type: seek
        weight: 2.5
        accumulator: 1.0
        slowing_radius: 0.02
      - type: separation
        weight: 0.4
        accumulator: 0.3
        radius: 0.025
        fov_deg: 300
  go_rest:
    doc: follow the navigation field to the rest place
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 0.8
        accumulator: 0.8
      - type: seek
        weight: 2.5
        accumulator: 0.8
        slowing_radius: 0.03
      - type: separation
        weight: 0.5
        accumulator: 0.3
        radius: 0.03
        fov_deg: 300
  rest:
    doc: >-
      creep on the rest spot along a level heading shared with resting mates (Rest sets it)
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.8
      - type: separation
        weight: 0.6
        accumulator: 0.3
        radius: 0.025
        fov_deg: 300
      - type: seek
        weight: 1.0
        accumulator: 0.5
        slowing_radius: 0.04
      - type: alignment
        weight: 0.5
        accumulator: 0.3
        radius: 0.15
        fov_deg: 360
      - type: balance
        weight: 0.2
        accumulator: 0.5
        gain: 0.5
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
  depth:
    doc: swim back into the species' depth band, keeping in step with neighbours
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.8
      - type: separation
        weight: 1.0
        accumulator: 0.3
        radius: 0.035
        fov_deg: 300
      - type: seek
        weight: 0.6
        accumulator: 0.6
      - type: alignment
        weight: 1.0
        accumulator: 0.3
        radius: 0.15
        fov_deg: 300
      - type: cohesion
        weight: 0.4
        accumulator: 0.2
        radius: 0.3
        fov_deg: 300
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
  wander:
    doc: roam the tank, in the band, apart from others
    behaviours:
      - type: containment
        weight: 1.0
        accumulator: 0.5
      - type: obstacle_avoidance
        weight: 1.0
        accumulator: 0.8
      - type: separation
        weight: 0.8
        accumulator: 0.3
        radius: 0.04
        fov_deg: 300
      - type: level
        weight: 1.0
        accumulator: 0.4
        falloff: 0.03
      - type: wander
        weight: 0.5
        accumulator: 0.5
        vertical: 0.15
        provenance_bias: 0.3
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

btstudio: tree/1
name: feed
description: 'Feed: go for food worth the distance, re-checking every tick that it still is.'
root:
  id: feed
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
steering:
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

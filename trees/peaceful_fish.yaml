btstudio: tree/1
name: peaceful_fish
description: >-
  The tree of the peaceful solitary species (bristlenose pleco, dwarf gourami, kuhli loach):
  the shared Flee, Feed and Rest subtrees, then Wander - keep the depth band, roam or pause.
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

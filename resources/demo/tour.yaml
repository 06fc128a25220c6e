# The demo `btstudio demo` and the studio's Help > Demo play: every behaviour of the
# community aquarium in about two minutes of simulated time. Each chapter sets the hour
# (the clock runs fast from `hour` to `to_hour` where given), applies its events (times
# from the chapter's start) and is announced in the aquarium header while it plays.
btstudio: demo/1
name: tour
description: schooling, feeding, a tap and the flight, a ram chase, dusk and rest, the pleco's night, courtship at dawn
aquarium: ../aquariums/community.yaml
behaviours:                       # what the report checks off: tree node ids that show it
  school: [school_roam]           # the tetras' School branch (schooling_fish)
  feed: [feed]
  flee: [flee]
  fight: [fight]
  rest: [rest]
  night_out: [bristlenose_pleco:wander]   # the pleco swims out at night
  courtship: [courtship]
chapters:
  - title: Schooling - the neon tetras keep together and turn as one
    hour: 10
    seconds: 15
    follow: neon_tetra
    shows: [school]
    overlays: [radar, velocity]
  - title: Feeding - flakes at the surface, pellets sink to the ground
    hour: 10.5
    seconds: 20
    follow: neon_tetra
    shows: [feed]
    overlays: [target, velocity]
    events:
      - {time: 1, type: drop_food, kind: flakes, point: [0.45, 0.48, 0.22], count: 12}
      - {time: 3, type: drop_food, kind: pellets, point: [0.80, 0.48, 0.30], count: 8}
  - title: A tap on the glass - every fish flees from it
    hour: 11
    seconds: 12
    follow: neon_tetra
    shows: [flee]
    overlays: [feelers, velocity]
    events:
      - {time: 1, type: tap, point: [0.6, 0.25, 0.45], strength: 3}
  - title: The rams defend their territory - display, feint and chase
    hour: 12
    seconds: 30
    follow: ram_cichlid
    shows: [fight]
    overlays: [target, radar]
  - title: Dusk - the day fish look for their rest places
    hour: 19.5
    to_hour: 22.5
    seconds: 20
    follow: neon_tetra
    shows: [rest]
    overlays: [target, rest]
  - title: Night - the bristlenose pleco leaves its crevice
    hour: 23
    to_hour: 2
    seconds: 15
    follow: bristlenose_pleco
    shows: [night_out]
    overlays: [target, feelers]
  - title: Dawn - the ram pair courts and cleans its stone
    hour: 6.8
    to_hour: 8.5
    seconds: 20
    follow: ram_cichlid
    shows: [courtship]
    overlays: [target]

# Hand-written style on purpose: comments, flow mappings, quoted text, x- and ui data.
btstudio: tree/1
name: all_builtins
description: Every built-in node type once.
x-author: {name: test, year: 2026}
root:
  id: root
  type: PrioritySelector
  params: {mode: resume}
  ui: {x: 0, y: 0, collapsed: false, comment: "yes"}
  children:
    - id: seq
      type: Sequence
      name: "1.0"
      children:
        - {id: m1, type: Mock, params: {statuses: [SUCCESS]}}
        - id: loop
          type: Loop
          params: {count: 3}
          children: [{id: m2, type: Mock, params: {statuses: [RUNNING, SUCCESS], by: tick}}]
    - id: rnd
      type: RandomSelector
      params: {weights: [1, 0.5]}
      children:
        - {id: m3, type: Mock, params: {statuses: [FAILED]}}
        - {id: m4, type: Mock, params: {statuses: [SUCCESS]}, x-note: keep}
    - id: conc
      type: Concurrent
      params: {failure_threshold: 2}
      children:
        - id: force
          type: ForceStatus
          params: {status: FAILED}
          children: [{id: m5, type: Mock, params: {statuses: [SUCCESS]}}]
        - id: far
          type: FailAsRunning
          children: [{id: m6, type: Mock, params: {statuses: [FAILED]}}]
    - id: retry
      type: Retry
      params: {attempts: 2}
      children:
        - id: cool
          type: Cooldown
          params: {period: 1.5}
          children:
            - id: limit
              type: Limit
              params: {max_running: 3}
              children:
                - id: bp
                  type: Breakpoint
                  params: {enabled: false, condition: "agent == 3 and time > 10"}
                  children:
                    - id: log
                      type: Log
                      params: {level: debug}
                      children: [{id: m7, type: Mock, params: {statuses: [ERROR]}}]

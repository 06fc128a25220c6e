btstudio: tree/1
name: bad_arity
root:
  id: root
  type: Retry
  params: {attempts: 1}
  children:
    - {id: a, type: Mock, params: {statuses: [SUCCESS]}}
    - {id: b, type: Mock, params: {statuses: [SUCCESS]}}

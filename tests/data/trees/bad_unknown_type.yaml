btstudio: tree/1
name: bad_unknown_type
root:
  id: root
  type: Sequense
  children:
    - {id: a, type: Mock, params: {statuses: [SUCCESS]}}

btstudio: tree/1
name: bad_duplicate_id
root:
  id: root
  type: Sequence
  children:
    - {id: twin, type: Mock, params: {statuses: [SUCCESS]}}
    - {id: twin, type: Mock, params: {statuses: [FAILED]}}

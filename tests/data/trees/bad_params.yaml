btstudio: tree/1
name: bad_params
root:
  id: root
  type: Cooldown
  params: {period: -1}
  children:
    - {id: a, type: Mock, params: {statuses: [SUCCESS], by: sometimes}}

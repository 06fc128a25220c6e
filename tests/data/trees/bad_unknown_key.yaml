btstudio: tree/1
name: bad_unknown_key
root:
  id: root
  type: Mock
  parms: {statuses: [SUCCESS]}

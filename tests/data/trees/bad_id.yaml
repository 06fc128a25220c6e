btstudio: tree/1
name: bad_id
root: {id: 9lives, type: Mock, params: {statuses: [SUCCESS]}}

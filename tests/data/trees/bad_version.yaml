btstudio: tree/2
name: bad_version
root: {id: root, type: Mock, params: {statuses: [SUCCESS]}}

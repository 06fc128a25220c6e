btstudio: tree/1
name: minimal
root: {id: only, type: Mock, params: {statuses: [SUCCESS]}}

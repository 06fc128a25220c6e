btstudio: tree/1
name: bad_missing_root

instance: does-not-exist.json

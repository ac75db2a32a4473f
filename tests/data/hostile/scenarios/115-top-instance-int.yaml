instance: 5

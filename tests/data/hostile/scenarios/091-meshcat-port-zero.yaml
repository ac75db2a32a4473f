meshcat: {port: 0}

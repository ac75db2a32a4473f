meshcat: {port: 1}

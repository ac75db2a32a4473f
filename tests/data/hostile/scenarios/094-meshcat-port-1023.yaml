meshcat: {port: 1023}

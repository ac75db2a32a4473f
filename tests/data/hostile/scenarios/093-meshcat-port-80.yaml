meshcat: {port: 80}

meshcat: {port: 65536}

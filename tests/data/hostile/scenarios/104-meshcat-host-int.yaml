meshcat: {host: 7}

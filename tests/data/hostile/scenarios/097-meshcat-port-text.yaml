meshcat: {port: '7000'}

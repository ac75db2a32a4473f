meshcat: {host: 'local host'}

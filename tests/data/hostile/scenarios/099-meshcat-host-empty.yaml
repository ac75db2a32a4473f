meshcat: {host: ''}

meshcat: {host: null}

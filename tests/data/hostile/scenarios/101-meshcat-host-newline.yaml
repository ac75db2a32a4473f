meshcat: {host: "localhost\nEvil: 1"}

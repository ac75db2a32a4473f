instance: /

instance: /dev/zero

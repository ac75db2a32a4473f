time_step: 0.004
---
time_step: 0.002

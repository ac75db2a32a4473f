# All ten pieces in two rows in front of the camera, inside the part of the table the
# picker reaches with a top-down grasp (x 0.55..0.90, y -0.30..0.55; drake_models/README.md).
# `tamp view` and `tamp render` use this scenario when none is given.
time_step: 0.004
pieces:
  - {shape: cross, x: 0.70, y: -0.20, yaw_deg: 10.0}
  - {shape: circular_sector, x: 0.70, y: -0.05, yaw_deg: 200.0}
  - {shape: pentagon, x: 0.70, y: 0.10, yaw_deg: 30.0}
  - {shape: trapezium, x: 0.70, y: 0.25, yaw_deg: 75.0}
  - {shape: trapezoid, x: 0.70, y: 0.40, yaw_deg: 300.0}
  - {shape: star5, x: 0.85, y: -0.20, yaw_deg: 20.0}
  - {shape: star6, x: 0.85, y: -0.05, yaw_deg: 5.0}
  - {shape: star8, x: 0.85, y: 0.10, yaw_deg: 15.0}
  - {shape: triangle, x: 0.85, y: 0.25, yaw_deg: 50.0}
  - {shape: hexagon, x: 0.85, y: 0.40, yaw_deg: 12.0}
camera: {enabled: true, width: 640, height: 480, fov: 1.0472}
visualise: true
meshcat: {host: localhost}

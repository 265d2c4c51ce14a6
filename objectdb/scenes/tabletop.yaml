# The paper's tabletop: spray bottle, drill, tray, a mug behind a plate, a bottle. Every object
# is in reach with room on each side for every relation (tests/grounding check it).
name: tabletop
table:
  center: [0.575, 0.0, -0.025]
  size: [0.85, 1.4, 0.05]
reach: {min: 0.28, max: 0.85}
objects:
  - id: spray_bottle_1
    name: spray_bottle
    # trigger and nozzle face left (+y): the hand comes from the robot's side with the
    # index finger on the trigger's front; facing away (+x), the capability map's
    # approaches only allow pinch grasps of the head, and those twist the bottle
    pose: {position: [0.34, 0.48, 0.0], orientation: [0, 0, 0.7071068, 0.7071068]}
    color: blue
  - id: drill_1
    name: drill
    pose: {position: [0.66, 0.36, 0.0], orientation: [0, 0, 0.7071068, 0.7071068]}
    color: orange
  - id: tray_1
    name: tray
    pose: {position: [0.44, -0.40, 0.0], orientation: [0, 0, 0.7071068, 0.7071068]}
    color: brown
  - id: plate_1
    name: plate
    pose: {position: [0.50, 0.15, 0.0], orientation: [0, 0, 0, 1]}
    color: white
  - id: mug_1
    name: mug
    pose: {position: [0.68, 0.03, 0.0], orientation: [0, 0, 0, 1]}
    color: white
  - id: bottle_1
    name: bottle
    pose: {position: [0.38, -0.06, 0.0], orientation: [0, 0, 0, 1]}
    color: green

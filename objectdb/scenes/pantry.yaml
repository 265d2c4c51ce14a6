# A shelf with room under it (its board 22 cm above the table), a mug, a glass and a bottle:
# the scene where `under`/`below` can be carried out. The shelf's open sides face the robot
# (-x) and away from it, its panels left and right, so a mug held from the side goes in from
# the front.
name: pantry
table:
  center: [0.575, 0.0, -0.025]
  size: [0.85, 1.4, 0.05]
reach: {min: 0.28, max: 0.85}
objects:
  - id: shelf_1
    name: shelf
    pose: {position: [0.68, -0.15, 0.0], orientation: [0, 0, 0, 1]}
    color: brown
  - id: mug_1
    name: mug
    pose: {position: [0.50, 0.10, 0.0], orientation: [0, 0, 0, 1]}
    color: red
  - id: glass_1
    name: glass
    pose: {position: [0.60, 0.32, 0.0], orientation: [0, 0, 0, 1]}
  - id: bottle_1
    name: bottle
    pose: {position: [0.34, 0.42, 0.0], orientation: [0, 0, 0, 1]}
    color: green

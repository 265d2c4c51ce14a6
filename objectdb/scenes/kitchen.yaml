# A kitchen counter: bread to cut, a knife, a glass, a screwdriver, a spoon and two mugs.
name: kitchen
table:
  center: [0.6, 0.0, -0.025]
  size: [0.8, 1.2, 0.05]
reach: {min: 0.28, max: 0.85}
objects:
  - id: bread_1
    name: bread
    pose: {position: [0.50, 0.02, 0.0], orientation: [0, 0, 0, 1]}
  - id: knife_1
    name: knife
    pose: {position: [0.40, -0.20, 0.0], orientation: [0, 0, 0, 1]}
  - id: glass_1
    name: glass
    pose: {position: [0.62, 0.28, 0.0], orientation: [0, 0, 0, 1]}
  - id: mug_1
    name: mug
    pose: {position: [0.42, 0.30, 0.0], orientation: [0, 0, 0, 1]}
    color: red
  - id: mug_2
    name: mug
    pose: {position: [0.68, -0.10, 0.0], orientation: [0, 0, 0, 1]}
    color: blue
  - id: screwdriver_1
    name: screwdriver
    pose: {position: [0.60, -0.32, 0.0], orientation: [0, 0, 0, 1]}
  - id: spoon_1
    name: spoon
    pose: {position: [0.42, 0.14, 0.0], orientation: [0, 0, 0, 1]}

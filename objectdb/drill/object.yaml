name: drill
synonyms:
  - power drill
  - electric drill
  - driller
  - drill driver
kind: device
verbs:
  - drill
  - bore
  - screw
  - use

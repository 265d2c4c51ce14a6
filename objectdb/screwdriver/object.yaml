name: screwdriver
synonyms:
  - driver
  - flathead
  - phillips screwdriver
kind: tool
verbs:
  - screw
  - unscrew
  - tighten
  - loosen

name: spray_bottle
synonyms:
  - spray bottle
  - spray
  - sprayer
  - atomizer
  - spritzer
kind: device
verbs:
  - spray
  - clean
  - wipe
  - mist
  - water
  - use

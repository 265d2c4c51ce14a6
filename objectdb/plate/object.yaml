name: plate
synonyms:
  - dish
  - dinner plate
kind: support
verbs:
  - serve
  - eat

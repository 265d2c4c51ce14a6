name: tray
synonyms:
  - serving tray
  - platter
kind: support
verbs:
  - carry
  - serve

name: glass
synonyms:
  - drinking glass
  - tumbler
  - water glass
kind: container
verbs:
  - pour
  - fill
  - drink

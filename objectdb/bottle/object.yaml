name: bottle
synonyms:
  - water bottle
  - plastic bottle
  - flask
kind: container
verbs:
  - pour
  - fill
  - drink

name: mug
synonyms:
  - cup
  - coffee mug
  - coffee cup
  - tea mug
kind: container
verbs:
  - drink
  - fill
  - pour

name: bread
synonyms:
  - loaf
  - loaf of bread
  - baguette
kind: passive
verbs:
  - eat

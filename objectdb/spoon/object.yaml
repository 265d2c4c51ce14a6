name: spoon
synonyms:
  - teaspoon
  - tablespoon
  - soup spoon
kind: tool
verbs:
  - stir
  - mix
  - scoop
  - serve
  - eat
  - taste

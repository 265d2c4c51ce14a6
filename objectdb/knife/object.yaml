name: knife
synonyms:
  - kitchen knife
  - bread knife
  - blade
kind: tool
verbs:
  - cut
  - slice
  - chop
  - carve
  - dice
  - spread
  - peel
  - trim

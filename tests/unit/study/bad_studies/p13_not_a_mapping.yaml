# A list at the top, not a mapping.
# One rule per file; the lines below say what validate must report (line path: message fragment).
# expect: 4 -: a study file must be a YAML mapping
- id: bad
- title: x

# Condition names too long for the session's 300-character cell column.
# One rule per file; the lines below say what validate must report (line path: message fragment).
# expect: 23 conditions: the condition names joined by commas are 327 characters; a within-subjects cell may have at most 300
id: bad-tower
title: A tower study with one mistake
design: within
task:
  type: tower-v1
  params:
    blocks:
      - {color: "#e4572e", size: small}
      - {color: "#29335c", size: large}
      - {color: "#f3a712", size: medium}
    towers:
      - {name: T1, order: [0, 1, 2]}
      - {name: T2, order: [2, 1, 0]}
    distances: {storage_prep: 2, prep_table: 1}
    exhaustion_rate: 8.2
    idle_timeout_s: 3
    step_cap: 150
agent:
  solver: {method: policy_iteration, discount: 0.9, epsilon: 0.01, max_iter: 1000}
conditions:
  - {name: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa0, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
  - {name: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa1, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
  - {name: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa2, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
  - {name: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa3, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}

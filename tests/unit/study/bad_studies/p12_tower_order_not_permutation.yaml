# A tower that stacks a block twice.
# One rule per file; the lines below say what validate must report (line path: message fragment).
# expect: 16 task.params.towers[1].order: must stack every block 0..2 once (got [2, 1, 1])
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
      - {name: T2, order: [2, 1, 1]}
    distances: {storage_prep: 2, prep_table: 1}
    exhaustion_rate: 8.2
    idle_timeout_s: 3
    step_cap: 150
agent:
  solver: {method: policy_iteration, discount: 0.9, epsilon: 0.01, max_iter: 1000}
conditions:
  - {name: value, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
  - {name: effort, weights: {value: 0.6, effort: 0.4, legibility: 0.0}}

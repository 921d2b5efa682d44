# A 10-block tower passed validate, then serve allocated 8 GiB and died.
# One rule per file; the lines below say what validate must report (line path: message fragment).
# expect: 10 task.params.blocks: a 10-block tower has 26,813,185 states and 41 actions (about 14.8 GiB to build and solve its 2 goal MDPs); the limit is 1,000,000 states and 2.0 GiB
id: bad-tower
title: A tower study with one mistake
design: within
task:
  type: tower-v1
  params:
    blocks:
      - {color: "#777777", size: small}
      - {color: "#777777", size: small}
      - {color: "#777777", size: small}
      - {color: "#777777", size: small}
      - {color: "#777777", size: small}
      - {color: "#777777", size: small}
      - {color: "#777777", size: small}
      - {color: "#777777", size: small}
      - {color: "#777777", size: small}
      - {color: "#777777", size: small}
    towers:
      - {name: T1, order: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}
      - {name: T2, order: [9, 8, 7, 6, 5, 4, 3, 2, 1, 0]}
    distances: {storage_prep: 2, prep_table: 1}
    exhaustion_rate: 8.2
    idle_timeout_s: 3
    step_cap: 150
agent:
  solver: {method: policy_iteration, discount: 0.9, epsilon: 0.01, max_iter: 1000}
conditions:
  - {name: value, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
  - {name: effort, weights: {value: 0.6, effort: 0.4, legibility: 0.0}}

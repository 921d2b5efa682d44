# post_test: a section given to a level none of whose statements or questions is given to.
# One rule per file; the lines below say what validate must report (line path: message fragment).
# expect: 33 post_test[0]: the post-test section 'table3' is given to level 'human' but none of its statements or questions is
id: bad-study
title: A study with one mistake
design: between
task:
  type: gridworld-v1
  params:
    width: 3
    height: 3
    start: [0, 0]
    goals:
      - {name: A, cell: [2, 2]}
      - {name: B, cell: [2, 0]}
    obstacles: [[1, 1]]
    costs: {idle: -1, cardinal: -1, diagonal: -1}
    goal_reward: 100
    first_mover: robot
    step_cap: 20
agent:
  effort: {idle: 0.0, cardinal: 0.5, diagonal: 0.9}
  solver: {method: value_iteration, discount: 0.9, epsilon: 0.01, max_iter: 1000}
conditions:
  - {name: value, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
  - {name: legibility, weights: {value: 0.5, effort: 0.0, legibility: 0.5}}
between_factor:
  name: co_leader
  levels:
    - {name: robot}
    - {name: human}
post_test:
  - id: table3
    levels: [human]
    items:
      - {id: q33, text: I prefer fetching., levels: [robot]}

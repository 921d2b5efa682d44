# post_test: a section id used twice, and an item or question id used in two sections (one
# survey.csv item_id must name one question).
# One rule per file; the lines below say what validate must report (line path: message fragment).
# expect: 36 post_test[1].id: post-test section id 'table2' is used twice (first at post_test[0])
# expect: 38 post_test[1].items[0].id: id 'q22' is used twice (first at post_test[0].items[0])
# expect: 40 post_test[1].open_questions[0].id: id 'q25' is used twice (first at post_test[0].open_questions[0])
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
post_test:
  - id: table2
    items:
      - {id: q22, text: I would work with the robot again.}
    open_questions:
      - {id: q25, text: "Which scenario did you prefer and why?"}
  - id: table2
    items:
      - {id: q22, text: I prefer fetching.}
    open_questions:
      - {id: q25, text: "Why?"}

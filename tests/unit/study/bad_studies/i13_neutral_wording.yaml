# Issue 13: a text shown before a participant has a level (the title, the description and the
# instructions on the landing page, the MTurk listing) names a placeholder: it needs a neutral
# value (between_factor.neutral), or every arrival would read one level's word before assignment.
# A neutral value for a placeholder no level fills is a typo (and leaves {teammate} without one).
# expect: 11 title: the placeholder {teammate} is shown before a participant has a level
# expect: 12 description: the placeholder {teammate} is shown before a participant has a level
# expect: 14 instructions[0]: the placeholder {Teammate} is shown before a participant has a level
# expect: 42 between_factor.neutral.teamate: no level fills {teamate}, so its neutral value is never used
# expect: 49 recruitment.mturk.title: the placeholder {teammate} is shown before a participant has a level
id: bad-study
title: Work with your {teammate}
description: "You and a {teammate} move one car."
instructions:
  - "{Teammate} and you take turns."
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
    - {name: robot, wording: {teammate: robot, Teammate: The robot}}
    - {name: human, wording: {teammate: human co-leader, Teammate: The human co-leader}}
  neutral:
    teamate: teammate
questionnaire:
  items:
    - {id: q1, text: "The {teammate} helped me."}
recruitment:
  platform: mturk
  mturk:
    title: "A game with a {teammate}"

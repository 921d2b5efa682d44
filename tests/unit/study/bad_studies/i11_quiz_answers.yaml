# The quiz's right answers (issue 11): correct: outside the quiz, a question id shared with an
# item, a quiz question without its answer, a multiple choice whose right set is empty.
# One rule per file; the lines below say what validate must report (line path: message fragment).
# expect: 39 questionnaire.questions[0].correct: correct: belongs to the quiz's questions only (a questionnaire's answers are not marked)
# expect: 41 questionnaire.questions[1].id: question id 'q1' is used twice (first at items[0])
# expect: 45 quiz.questions[0].correct: quiz question 'n' needs its right answer (correct:)
# expect: 52 quiz.questions[1].correct: correct: a multiple choice question of the quiz needs at least one right option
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
questionnaire:
  items:
    - {id: q1, text: "It helped."}
  questions:
    - type: multiple_choice
      id: noticed
      text: "What?"
      options: [{value: 1, label: "A"}, {value: 2, label: "B"}]
      correct: [1]
    - type: number
      id: q1
      text: "How many?"
quiz:
  questions:
    - type: number
      id: n
      text: "How many?"
    - type: multiple_choice
      id: m
      text: "Which?"
      options: [{value: 1, label: "A"}, {value: 2, label: "B"}]
      correct: []

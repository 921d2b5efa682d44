# Typed questions (issue 11): options alike in value or label, min above max, an unknown type,
# a text longer than the server takes, a quiz's correct answer that is no option, a free text in
# the quiz.
# One rule per file; the lines below say what validate must report (line path: message fragment).
# expect: 44 questionnaire.questions[0].options[1].value: option value '1' is used twice (first at options[0])
# expect: 44 questionnaire.questions[0].options[1].label: option label 'a lot' is used twice (first at options[0])
# expect: 49 questionnaire.questions[1].max: max 5 is below min 10
# expect: 50 questionnaire.questions[2].type: the type 'slider': a question's type is one of text, single_choice, multiple_choice, number
# expect: 56 questionnaire.questions[3].max_length: Input should be less than or equal to 5000 (got 6000)
# expect: 68 quiz.questions[0].correct: correct: 3 is not one of the options' values (1, 2)
# expect: 69 quiz.questions[1].type: the type 'text': a quiz question's type is one of single_choice, multiple_choice, number (a quiz's answers are marked: a free text cannot be)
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
    - type: single_choice
      id: helped
      text: "How much?"
      options:
        - {value: 1, label: "A lot"}
        - {value: 1, label: "a  lot"}
    - type: number
      id: moves
      text: "How many?"
      min: 10
      max: 5
    - type: slider
      id: s
      text: "?"
    - type: text
      id: word
      text: "One word"
      max_length: 6000
    - type: multiple_choice
      id: noticed
      text: "What?"
      options: [{value: 1, label: "A"}, {value: 2, label: "B"}]
      correct: [1]
quiz:
  questions:
    - type: single_choice
      id: g
      text: "Where?"
      options: [{value: 1, label: "Here"}, {value: 2, label: "There"}]
      correct: 3
    - type: text
      id: t
      text: "Why?"

# Every question type and the comprehension quiz, on a tiny stand-in task (no shipped study uses
# them yet): free text with a length limit, single and multiple choice, numbers (whole and
# decimal, bounded), required and optional questions, and a quiz after the instructions with two
# attempts. The task and the teammate are only here so that the study runs.
id: question-types
title: A car on a small grid
instructions:
  - "You and the robot take turns moving one car on a small grid."
  - "The car must reach the green square; each move costs one point."
quiz:
  max_attempts: 2
  questions:
    - type: single_choice
      id: quiz_goal
      text: "Where must the car go?"
      options:
        - {value: 1, label: "To the green square"}
        - {value: 2, label: "To the robot"}
        - {value: 3, label: "Anywhere"}
      correct: 1
    - type: multiple_choice
      id: quiz_moves
      text: "Who moves the car? (tick every one that applies)"
      options:
        - {value: 1, label: "You"}
        - {value: 2, label: "The robot"}
        - {value: 3, label: "Nobody"}
      correct: [1, 2]
    - type: number
      id: quiz_cost
      text: "How many points does one move cost?"
      integer: true
      min: 0
      max: 100
      correct: 1
  screened_out_code: SCREENED1
design: between
task:
  type: gridworld-v1
  params:
    width: 3
    height: 3
    start: [0, 0]
    goals:
      - {name: A, cell: [2, 2]}
    obstacles: [[1, 1]]
    costs: {idle: -1, cardinal: -1, diagonal: -1}
    goal_reward: 100
    first_mover: robot
    step_cap: 20
agent:
  effort: {idle: 0.0, cardinal: 0.5, diagonal: 0.9}
  solver: {method: value_iteration, discount: 0.9, epsilon: 0.01, max_iter: 1000}
conditions:
  - {name: value, label: Value, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
trials:
  goal_order: yaml
questionnaire:
  title: About this round
  items:
    - {id: fluent, subscale: fluency, text: "The robot and I worked fluently together."}
  questions:
    - type: single_choice
      id: helped
      text: "How much did the robot help?"
      required: true
      options:
        - {value: 0, label: "Not at all"}
        - {value: 1, label: "A little"}
        - {value: 2, label: "A lot"}
    - type: multiple_choice
      id: noticed
      text: "What did you notice about the robot?"
      options:
        - {value: 1, label: "It waited for me"}
        - {value: 2, label: "It went first"}
        - {value: 3, label: "It took a long way"}
    - type: number
      id: rounds
      text: "How many moves did the round take?"
      required: true
      integer: true
      min: 1
      max: 50
      unit: moves
    - type: number
      id: minutes
      text: "About how long did the round feel, in minutes?"
      min: 0
      max: 60
      unit: minutes
    - type: text
      id: one_word
      text: "The robot in one word"
      max_length: 20
      required: true
post_test:
  - id: about_you
    title: A few more questions
    questions:
      - type: single_choice
        id: played_before
        text: "Have you played a game like this before?"
        options:
          - {value: 1, label: "Yes"}
          - {value: 0, label: "No"}
      - type: text
        id: comments
        text: "Any comments on the study?"
        max_length: 300
demographics: {}
debrief: Thank you for taking part.
notes:
  - "Choice questions store the option's value (survey.csv raw); a multiple choice stores its values in the options' order joined by commas (text)."
  - "A whole-number question stores its number as raw; a decimal one stores its plain decimal form as text."
  - "Two quiz attempts; after the second wrong one the session ends as screened_out, with Prolific's screen-out code SCREENED1."

# A tiny mixed design (issue 10's groundwork): three TASC conditions within subjects, all 3! = 6
# orders, crossed with a between-subjects factor (the teammate presented as a robot or as a human
# co-leader, as in the Tercio paper), so 12 cells. The wording changes by level through
# {placeholders}; one item, one open question and the post-study question go to one level only.
id: mixed-design
title: Drive the car with your {teammate}
instructions:
  - "{Teammate} and you take turns moving one car on a small grid."
  - "Reach your goal in as few moves as you can; the {teammate} does not know it."
design: within
between_factor:
  name: co_leader
  levels:
    - name: robot
      label: Robot co-leader
      wording: {teammate: robot, Teammate: The robot, worker: human worker}
    - name: human
      label: Human co-leader
      wording: {teammate: human co-leader, Teammate: The human co-leader, worker: human co-leader}
  # Before Start (the landing page, the study list): words that name neither level.
  neutral: {teammate: teammate, Teammate: Your teammate}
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
  - {name: manual, label: "You lead the {teammate}", weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
  - {name: semi, label: "You share with the {teammate}", weights: {value: 0.5, effort: 0.0, legibility: 0.5}}
  - {name: autonomous, label: "The {teammate} leads", weights: {value: 0.1, effort: 0.1, legibility: 0.8}}
trials:
  goal_order: yaml
consent:
  paragraphs:
    - "You will play a short game with a {teammate}, then answer questions about it."
questionnaire:
  title: About the {teammate}
  items:
    - {id: q1, subscale: fluency, text: "The {teammate} and I worked fluently together."}
    - {id: q2, subscale: fluency, reverse: true, text: "The {teammate} slowed the {worker} down. Braces stay: {{not a placeholder}}."}
    - {id: q3, text: "I would rather have worked with a robot.", levels: [human]}
  open_questions:
    - {id: roles, text: "How did you split the work with the {teammate}?", levels: [human]}
post_study:
  question: Which way of sharing the work with the {teammate} did you prefer?
  choices: [Manual, Semi-autonomous, Autonomous]
  levels: [robot]
debrief: Thank you. The {teammate} was a computer program in both groups.

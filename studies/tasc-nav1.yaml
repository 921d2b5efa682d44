# TASC navigation study 1 (Chang et al., section V.A): the participant knows the goal, the robot
# infers it. One-way between-subjects over three weight settings.
id: tasc-nav1
title: Drive the car together
description: >
  You and a robot teammate take turns moving one remote-controlled car on a grid. Your goal is
  the dark green cell. The robot does not know which goal is yours; it watches your moves.
instructions:
  - The robot moves first, then you, then the robot, and so on, one cell at a time.
  - Your goal is the dark green cell. The light green cells are other possible goals.
  - On your turn, click one of the blue cells to move the car there, or press "Stay" to stay put.
  - Every move costs a point; reaching your goal earns 100. Reach it in as few moves as you can.
design: between
task:
  type: gridworld-v1
  participant_knows_goal: true
  params:
    width: 10
    height: 10
    # The paper gives neither the start nor the obstacles (Fig. 1a is not to scale in our copy).
    # Our choice: start near the top middle, and a few walls that make some straight paths bend.
    start: [4, 1]
    goals:                       # the paper's G = [(0,4), (9,5), (2,9), (8,9)], (x, y)
      - {name: A, cell: [0, 4]}
      - {name: B, cell: [9, 5]}
      - {name: C, cell: [2, 9]}
      - {name: D, cell: [8, 9]}
    obstacles: [[2, 3], [2, 4], [6, 3], [7, 3], [4, 6], [5, 6], [5, 7]]
    goal_reward: 100             # "a reward of 100 at the goal, -1 otherwise"
    costs: {idle: -1, cardinal: -1, diagonal: -1}
    first_mover: robot           # the authors' study pages let the robot move first
    step_cap: 60                 # a trial fails after 60 moves without reaching the goal (ours)
agent:
  type: tasc
  robot_knows_goal: false
  effort: {idle: 0.0, cardinal: 0.5, diagonal: 0.9}   # Pr[E|a], section V.A
  solver: {method: value_iteration, discount: 0.9, epsilon: 0.01, max_iter: 1000}
# Robots are named by the position the participant meets them in (here every participant meets
# Robot Blue), never by condition, so a name tells nothing about the condition;
# conditions[].robot: {name, color} would name them per condition instead.
conditions:
  - {name: value, label: Value, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
  - {name: equal, label: Equal, weights: {value: 0.333, effort: 0.333, legibility: 0.333}}
  - {name: legibility, label: Legibility, weights: {value: 0.1, effort: 0.1, legibility: 0.8}}
trials:
  goal_order: random             # all four goals per session, in random order
  practice_trials: 1             # one practice trial first, with a random goal
consent:
  paragraphs:
    - This is a research study about how people work with robot teammates. You will play a short game with a simulated robot, then answer questions about it. It takes about 10 minutes.
    - Taking part is voluntary; you may stop at any time by closing the page. We record your moves in the game and your answers. We do not ask for your name; your worker id is stored only in a coded (pseudonymized) form in the data we analyse.
    - If you have questions about this study, contact the researcher named in the task listing.
questionnaire:
  title: About the robot teammate you just played with
  intro: Please rate how much you agree with each statement about the robot in the games you just played.
  scale: {points: 5, labels: [Strongly disagree, Disagree, Neither agree nor disagree, Agree, Strongly agree]}
  # Every item must be answered (the page names the ones left blank); `required: false` here or
  # on an item lets participants skip.
  items:                       # the paper's Table I, worded for this task (ours); "reverse" items score 6 - answer
    - {id: mr1, subscale: MR, text: "The robot perceived accurately which goal I was driving to."}
    - {id: mr2, subscale: MR, reverse: true, text: "The robot did not understand what I was trying to accomplish."}
    - {id: mr3, subscale: MR, text: "I knew which goal the robot was going towards."}
    - {id: cja1, subscale: CJA, reverse: true, text: "The robot was lazy."}
    - {id: cja2, subscale: CJA, text: "The robot put forth its best effort."}
    - {id: check, attention_answer: 2, text: "To show that you are reading carefully, select Disagree for this statement."}
    - {id: cms1, subscale: CMS, text: "The robot tried to help me."}
    - {id: cms2, subscale: CMS, reverse: true, text: "The robot did not cooperate with me."}
    - {id: cms3, subscale: CMS, text: "The robot wanted to make the task easier for me."}
    - {id: cms4, subscale: CMS, reverse: true, text: "The robot did not care about supporting me."}
demographics:
  ask_age: true
debrief: Thank you for taking part! The robot's behaviour differed between participants; this helps us learn which robot behaviour people find the most team-like.
recruitment:
  platform: mturk              # an MTurk link; the same study also works from a plain or Prolific link
  # The one code a Prolific participant is shown (on the completion page, with the debrief and a
  # button back to Prolific) and Prolific expects; it must match the URL's cc.
  prolific_completion_code: TEAMSTUDY
  prolific_completion_url: https://app.prolific.com/submissions/complete?cc=TEAMSTUDY
  payment: "$1.50 for about 10 minutes"
assignment:
  per_cell: 51
  lease_minutes: 30
  counterbalance: permutations
exclusions:
  first_session_only: true
  incomplete_questionnaire: true
  straight_lining: true
  attention_check: true
notes:
  - Start cell and obstacles are our choice; the paper does not give them.
  - A diagonal move only needs its target cell free (corner cutting allowed); the paper is silent.
  - Trial reward = goal reward + the cost of every move by both agents, idles included.

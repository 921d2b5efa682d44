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
conditions:
  - {name: value, label: Value, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
  - {name: equal, label: Equal, weights: {value: 0.333, effort: 0.333, legibility: 0.333}}
  - {name: legibility, label: Legibility, weights: {value: 0.1, effort: 0.1, legibility: 0.8}}
trials:
  goal_order: random             # all four goals per session, in random order
notes:
  - Start cell and obstacles are our choice; the paper does not give them.
  - A diagonal move only needs its target cell free (corner cutting allowed); the paper is silent.
  - Trial reward = goal reward + the cost of every move by both agents, idles included.

# TASC navigation study 2 (Chang et al., section V.B): the robot is told the goal, the participant
# is not. One-way within-subjects over two weight settings, order counterbalanced.
id: tasc-nav2
title: Follow the robot to its goal
description: >
  You and a robot teammate take turns moving one remote-controlled car on a grid. Only the robot
  knows which of the three green cells is the goal. Help it get there.
instructions:
  - The robot moves first, then you, then the robot, and so on, one cell at a time.
  - The goal is one of the three green cells; only the robot knows which. Watch its moves.
  - On your turn, click one of the blue cells to move the car there, or press "Stay" to stay put.
  - The trial ends when the car reaches the robot's goal. Every move costs points; use few moves.
design: within
task:
  type: gridworld-v1
  participant_knows_goal: false
  params:
    width: 10
    height: 10
    start: [0, 4]                # not given in the paper: ours, on the left edge, mid-height
    goals:                       # the paper's G = [(9,1), (9,5), (9,8)]
      - {name: A, cell: [9, 1]}
      - {name: B, cell: [9, 5]}
      - {name: C, cell: [9, 8]}
    obstacles: []                # "removed all the obstacles"
    goal_reward: 100
    costs: {idle: -1, cardinal: -1, diagonal: -2}
    first_mover: robot
    step_cap: 60
agent:
  type: tasc
  robot_knows_goal: true         # G_R is the trial's goal; the belief is one-hot on it
  effort: {idle: 0.0, cardinal: 0.5, diagonal: 0.9}
  solver: {method: value_iteration, discount: 0.9, epsilon: 0.01, max_iter: 1000}
conditions:
  - {name: value, label: Value, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
  - {name: legibility, label: Legibility, weights: {value: 0.7, effort: 0.0, legibility: 0.3}}
trials:
  goal_order: random             # all three goals per condition, in random order
notes:
  - Idle costs -1 (the paper prices only cardinal -1 and diagonal -2 moves; we price staying like a step).
  - Start cell is our choice; the paper does not give it.
  - Within-subjects - each session plays every condition; the condition order rotates across sessions.

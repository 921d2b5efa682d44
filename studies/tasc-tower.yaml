# TASC tower assembly study (Chang et al., section V.C): the participant knows which of three towers
# to build, the robot infers it; both move a block at every time step. One-way within-subjects over
# two weight settings, order counterbalanced.
id: tasc-tower
title: Build the tower together
description: >
  You and a robot teammate build a tower of blocks. Blocks go from storage to the prep area, and
  from prep onto the table. Moving blocks tires you: watch the exhaustion meter. The robot does not
  know which tower you are building; it watches what you do.
instructions:
  - Drag a block from storage to prep, or from prep onto the top of the table. Only the top block of the table can be taken off (back to prep).
  - Build the tower shown beside the table, bottom block first.
  - Big blocks are heavy - they move slowly and tire you more. The robot can move blocks too.
  - If the exhaustion meter reaches 100%, the tower starts over from the beginning.
  - If you wait for 3 seconds, the robot moves on its own.
design: within
task:
  type: tower-v1
  participant_knows_goal: true
  params:
    # Sizes are ours (the paper gives none): small 1, medium 2, large 3 units.
    blocks:
      - {color: "#e4572e", size: small}     # 0
      - {color: "#29335c", size: medium}    # 1
      - {color: "#f3a712", size: large}     # 2
      - {color: "#669bbc", size: small}     # 3
      - {color: "#a8c686", size: medium}    # 4
      - {color: "#8e5572", size: large}     # 5
      - {color: "#4c956c", size: medium}    # 6
    towers:                                  # the authors' stacking orders, bottom to top
      - {name: T1, order: [5, 2, 1, 3, 4, 6, 0]}
      - {name: T2, order: [4, 2, 5, 1, 3, 6, 0]}
      - {name: T3, order: [2, 5, 4, 0, 6, 1, 3]}
    distances: {storage_prep: 2, prep_table: 1}
    goal_reward: 100
    reward_offset: 8                         # R_i(s) = correct run from the bottom - 8
    # Percent per second of dragging, set from measured solo builds: with the simulated drag
    # durations (0.35 s reaction + distance at 600/size px/s, 140 px per distance unit) a solo build
    # drags for 14.7 s, so 8.2 %/s takes it to 120%; tests/sim/test_tower_pacing.py measures both that
    # and the share a helpful robot saves.
    exhaustion_rate: 8.2
    exhaustion_limit: 100
    idle_timeout_s: 3
    speed_cap: 600                           # px/s for a size-1 block; 600/size for bigger ones
    step_cap: 150                            # time steps before a trial fails (ours)
agent:
  type: tasc
  robot_knows_goal: false
  solver: {method: policy_iteration, discount: 0.9, epsilon: 0.01, max_iter: 1000}
conditions:
  - {name: value, label: Value, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
  - {name: effort, label: Effort, weights: {value: 0.6, effort: 0.4, legibility: 0.0}}
trials:
  goal_order: random                         # all three towers per condition, in random order
  practice_trials: 1                         # one practice tower first (first condition's robot)
notes:
  - Block sizes and colours are ours; the paper gives none.
  - Trial reward = sum over time steps of R_i in the state the step began in, plus the goal reward when the tower is built.
  - A drop on an illegal area, or a release without moving, is an idle move; a robot move made illegal by the participant's move is void.
  - The exhaustion meter adds rate x (drop time - press time) by the server's clock; at 100% the tower starts over.

# Per-condition settings (issue 11 §3) on a tiny grid, within subjects: the second condition plays
# its own grid (task_params: wider, other goals), names its own robot, and plays five test trials
# from its two goals; the first plays the study's grid, one trial per goal.
id: per-condition
title: Two grids
instructions:
  - "You and the robot take turns moving one car on a small grid."
design: within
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
  - name: value
    weights: {value: 1.0, effort: 0.0, legibility: 0.0}
    robot: {name: Robot Ada, color: "#1f5fbf"}
  - name: legibility
    weights: {value: 0.5, effort: 0.0, legibility: 0.5}
    robot: {name: Robot Max, color: "#b04a00"}
    test_trials: 5
    task_params:
      width: 4
      goals:
        - {name: B, cell: [3, 0]}
        - {name: C, cell: [3, 2]}
trials:
  goal_order: random
debrief: Thank you for taking part.
notes:
  - "task_params replace the study's keys of task.params for that condition only (here width and goals); the rest is kept."

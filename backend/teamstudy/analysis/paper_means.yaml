# The papers' reported means (and SDs) for the shipped studies, with where each number is printed,
# for the report's side-by-side table. `measure` is the report's name of the measure (a task
# measure's label, a subscale's name); `group` is measure, subscale or share. Times marked
# `time_scaled: true` are the paper's real seconds: the report sets them beside ours divided by
# the study's task.params.time_scale (the shipped Tercio study runs at 0.15).
# Papers: /work/shared/papers/tasc.txt (TASC), chaski.txt (Chaski), decision-authority-tercio.txt.
tasc-nav1:
  paper: "TASC, first navigation study (N = 153, 51 per condition)"
  rows:
    - {group: measure, measure: Reward, condition: value, mean: 91.33, sd: 3.34, where: "Table II"}
    - {group: measure, measure: Reward, condition: equal, mean: 90.65, sd: 3.11, where: "Table II"}
    - {group: measure, measure: Reward, condition: legibility, mean: 87.32, sd: 2.73, where: "Table II"}
    - {group: measure, measure: "Task time (s)", condition: value, mean: 31.12, sd: 32.12, where: "Table II"}
    - {group: measure, measure: "Task time (s)", condition: equal, mean: 35.49, sd: 46.75, where: "Table II"}
    - {group: measure, measure: "Task time (s)", condition: legibility, mean: 37.48, sd: 20.32, where: "Table II"}
    # Table II's path lengths look like the sum over the four goals (its rewards are per goal):
    # ours is the mean per goal, so x 4 is the comparable figure.
    - {group: measure, measure: Path length, condition: value, mean: 34.51, sd: 12.83, where: "Table II"}
    - {group: measure, measure: Path length, condition: equal, mean: 36.98, sd: 11.54, where: "Table II"}
    - {group: measure, measure: Path length, condition: legibility, mean: 50.37, sd: 10.35, where: "Table II"}
    - {group: measure, measure: Human counter moves, condition: value, mean: 0.10, sd: 0.36, where: "Table II"}
    - {group: measure, measure: Human counter moves, condition: equal, mean: 0.49, sd: 1.05, where: "Table II"}
    - {group: measure, measure: Human counter moves, condition: legibility, mean: 0.53, sd: 1.36, where: "Table II"}
    - {group: subscale, measure: MR, condition: value, mean: 3.69, sd: 0.98, where: "Sec. V-A, text"}
    - {group: subscale, measure: MR, condition: equal, mean: 3.78, sd: 0.90, where: "Sec. V-A, text"}
    - {group: subscale, measure: MR, condition: legibility, mean: 3.30, sd: 1.03, where: "Sec. V-A, text"}
    - {group: subscale, measure: CJA, condition: value, mean: 4.33, sd: 0.77, where: "Sec. V-A, text"}
    - {group: subscale, measure: CJA, condition: equal, mean: 4.25, sd: 0.90, where: "Sec. V-A, text"}
    - {group: subscale, measure: CJA, condition: legibility, mean: 3.87, sd: 0.93, where: "Sec. V-A, text"}
    - {group: subscale, measure: CMS, condition: value, mean: 4.03, sd: 0.71, where: "Sec. V-A, text"}
    - {group: subscale, measure: CMS, condition: equal, mean: 4.02, sd: 0.76, where: "Sec. V-A, text"}
    - {group: subscale, measure: CMS, condition: legibility, mean: 3.58, sd: 0.87, where: "Sec. V-A, text"}
tasc-nav2:
  paper: "TASC, modified navigation study (N = 34, within subjects)"
  rows:
    - {group: measure, measure: Reward, condition: value, mean: 88.75, sd: 1.37, where: "Table III"}
    - {group: measure, measure: Reward, condition: legibility, mean: 88.75, sd: 2.36, where: "Table III"}
    - {group: measure, measure: "Task time (s)", condition: value, mean: 46.41, sd: 25.24, where: "Table III"}
    - {group: measure, measure: "Task time (s)", condition: legibility, mean: 42.76, sd: 19.24, where: "Table III"}
    - {group: measure, measure: "1st correct prediction (robot moves)", condition: value, mean: 2.65, sd: 0.87, where: "Table III"}
    - {group: measure, measure: "1st correct prediction (robot moves)", condition: legibility, mean: 1.49, sd: 0.54, where: "Table III"}
    - {group: measure, measure: Confidence changes, condition: value, mean: 2.24, sd: 0.94, where: "Table III"}
    - {group: measure, measure: Confidence changes, condition: legibility, mean: 1.73, sd: 1.03, where: "Table III"}
    - {group: subscale, measure: MR, condition: value, mean: 3.72, sd: 1.04, where: "Sec. V-B, text"}
    - {group: subscale, measure: MR, condition: legibility, mean: 4.01, sd: 0.99, where: "Sec. V-B, text"}
    - {group: subscale, measure: CJA, condition: value, mean: 3.99, sd: 1.08, where: "Sec. V-B, text"}
    - {group: subscale, measure: CJA, condition: legibility, mean: 4.18, sd: 1.06, where: "Sec. V-B, text"}
    - {group: subscale, measure: CMS, condition: value, mean: 3.66, sd: 0.99, where: "Sec. V-B, text"}
    - {group: subscale, measure: CMS, condition: legibility, mean: 3.70, sd: 0.97, where: "Sec. V-B, text"}
tasc-tower:
  paper: "TASC, tower assembly study (N = 28, within subjects)"
  rows:
    - {group: measure, measure: Reward, condition: value, mean: 55.18, sd: 16.11, where: "Table IV"}
    - {group: measure, measure: Reward, condition: effort, mean: 53.56, sd: 11.68, where: "Table IV"}
    - {group: measure, measure: "Task time (s)", condition: value, mean: 49.47, sd: 12.90, where: "Table IV"}
    - {group: measure, measure: "Task time (s)", condition: effort, mean: 51.38, sd: 16.00, where: "Table IV"}
    - {group: measure, measure: "Exhaustion (%)", condition: value, mean: 65.17, sd: 11.59, where: "Table IV"}
    - {group: measure, measure: "Exhaustion (%)", condition: effort, mean: 58.87, sd: 11.61, where: "Table IV"}
    - {group: subscale, measure: MR, condition: value, mean: 4.15, sd: 0.64, where: "Sec. V-C, text"}
    - {group: subscale, measure: MR, condition: effort, mean: 4.46, sd: 0.57, where: "Sec. V-C, text"}
    - {group: subscale, measure: CJA, condition: value, mean: 4.36, sd: 0.80, where: "Sec. V-C, text"}
    - {group: subscale, measure: CJA, condition: effort, mean: 4.52, sd: 0.67, where: "Sec. V-C, text"}
    - {group: subscale, measure: CMS, condition: value, mean: 4.31, sd: 0.64, where: "Sec. V-C, text (MS)"}
    - {group: subscale, measure: CMS, condition: effort, mean: 4.51, sd: 0.55, where: "Sec. V-C, text (MS)"}
chaski-teaming:
  paper: "Chaski (Shah et al., N = 10 teams, 5 per group)"
  rows:
    - {group: measure, measure: "Human idle time (s), test trial 1", condition: implicit, mean: 5, sd: 10, where: "Sec. 6.1, text", time_scaled: true}
    - {group: measure, measure: "Human idle time (s), test trial 2", condition: implicit, mean: 8, sd: 11, where: "Sec. 6.1, text", time_scaled: true}
    - {group: measure, measure: "Human idle time (s), test trial 1", condition: explicit, mean: 45, sd: 34, where: "Sec. 6.1, text", time_scaled: true}
    - {group: measure, measure: "Human idle time (s), test trial 2", condition: explicit, mean: 43, sd: 33, where: "Sec. 6.1, text", time_scaled: true}
    - {group: measure, measure: "Completion time (s), test trial 1", condition: implicit, mean: 816, sd: 114, where: "Sec. 6.2, text (13.6 min, SD 1.9)", time_scaled: true}
    - {group: measure, measure: "Completion time (s), test trial 2", condition: implicit, mean: 672, sd: 168, where: "Sec. 6.2, text (11.2 min, SD 2.8)", time_scaled: true}
    - {group: measure, measure: "Completion time (s), test trial 1", condition: explicit, mean: 924, sd: 222, where: "Sec. 6.2, text (15.4 min, SD 3.7)", time_scaled: true}
    - {group: measure, measure: "Completion time (s), test trial 2", condition: explicit, mean: 726, sd: 174, where: "Sec. 6.2, text (12.1 min, SD 2.9)", time_scaled: true}
tercio-authority:
  paper: "Tercio decision authority (Gombolay et al., N = 24 per experiment)"
  rows:
    - {level: robot, group: measure, measure: "Rescheduling time (s)", condition: autonomous, mean: 30, sd: 0, where: "Sec. 5.1.2, text", time_scaled: true}
    - {level: robot, group: measure, measure: "Rescheduling time (s)", condition: semi, mean: 108, sd: 69, where: "Sec. 5.1.2, text", time_scaled: true}
    - {level: robot, group: measure, measure: "Rescheduling time (s)", condition: manual, mean: 315, sd: 154, where: "Sec. 5.1.2, text", time_scaled: true}
    - {level: robot, group: measure, measure: "Assembly time (s)", condition: autonomous, mean: 520, sd: 60.6, where: "Sec. 5.1.2, text; Fig. 7", time_scaled: true}
    - {level: robot, group: measure, measure: "Assembly time (s)", condition: semi, mean: 564, sd: 83.9, where: "Sec. 5.1.2, text; Fig. 7", time_scaled: true}
    - {level: robot, group: measure, measure: "Assembly time (s)", condition: manual, mean: 582, sd: 115, where: "Sec. 5.1.2, text; Fig. 7", time_scaled: true}
    - {level: robot, group: share, measure: "Work the subject was assigned, % difference from the autonomous allocation", condition: semi, mean: 12, sd: 5, where: "Sec. 5.1.3, text; Fig. 8"}
    - {level: robot, group: share, measure: "Work the subject was assigned, % difference from the autonomous allocation", condition: manual, mean: 11, sd: 5, where: "Sec. 5.1.3, text; Fig. 8"}
    - {level: human, group: measure, measure: "Rescheduling time (s)", condition: autonomous, mean: 30, sd: 0, where: "Sec. 5.2, text; Fig. 10", time_scaled: true}
    - {level: human, group: measure, measure: "Rescheduling time (s)", condition: semi, mean: 106, sd: 60.8, where: "Sec. 5.2, text; Fig. 10", time_scaled: true}
    - {level: human, group: measure, measure: "Rescheduling time (s)", condition: manual, mean: 220, sd: 95.9, where: "Sec. 5.2, text; Fig. 10", time_scaled: true}
    - {level: human, group: share, measure: "Work the subject was assigned, % difference from the autonomous allocation", condition: semi, mean: -10.598, sd: 28.096, where: "Sec. 5.2, text; Fig. 12"}
    - {level: human, group: share, measure: "Work the subject was assigned, % difference from the autonomous allocation", condition: manual, mean: 7.274, sd: 27.927, where: "Sec. 5.2, text; Fig. 12"}
    - {level: robot, group: count, measure: "Trials in which the co-leader fetched more kits for the assistant than for the subject", condition: autonomous, mean: 6, where: "Sec. 5.1.3, text; Fig. 9 (of 24 trials)"}
    - {level: human, group: count, measure: "Trials in which the co-leader fetched more kits for the assistant than for the subject", condition: autonomous, mean: 12, where: "Sec. 5.2, text; Fig. 13 (of 24 trials)"}
    - {level: human, group: count, measure: "Trials in which the co-leader fetched more kits for the assistant than for the subject", condition: manual, mean: 12, where: "Sec. 5.2, text; Fig. 13 (of 24 trials)"}

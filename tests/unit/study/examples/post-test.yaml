# The post-test questionnaires of the Tercio paper (decision-authority-tercio, Tables 2 and 3) on a
# tiny stand-in task: three conditions within subjects crossed with the co-leader factor (robot or
# human), as in the paper's 2x3 mixed design. The post_test sections and the between_factor's
# wording are the paper's, ready for studies/tercio-authority.yaml; the task, the conditions'
# weights and the one post-trial statement are only here so that the study runs.
id: post-test
title: Work with your co-leader
instructions:
  - "You and the {robot} take turns moving one car on a small grid."
design: within
between_factor:
  name: co_leader
  levels:
    - name: robot
      label: Robot co-leader (experiment 1)
      # Table 2's swap (section 4.10): "PR2" becomes "human co-leader" and "human teammate"
      # becomes "human assistant"; "robot" becomes "human co-leader" (Table 1's rule: a team
      # with a human co-leader has no robot to "work with again").
      wording: {pr2: PR2, robot: robot, human_teammate: human teammate}
    - name: human
      label: Human co-leader (experiment 2)
      wording: {pr2: human co-leader, robot: human co-leader, human_teammate: human assistant}
  # Before Start (the landing page, the study list): a word that names neither level.
  neutral: {robot: co-leader}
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
  - {name: manual, label: Manual, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
  - {name: semi, label: Semi-autonomous, weights: {value: 0.5, effort: 0.0, legibility: 0.5}}
  - {name: autonomous, label: Autonomous, weights: {value: 0.1, effort: 0.1, legibility: 0.8}}
trials:
  goal_order: yaml
questionnaire:
  title: About this round
  items:
    - {id: q14, subscale: fluency, text: "I was satisfied by the team's performance."}
post_test:
  # Table 2, post-test questionnaire #1: everyone, once, after the three trials.
  - id: overall_preference
    title: Your overall preference
    intro: >-
      You have now worked under all three ways of allocating the work. A few last questions
      about them as a whole.
    items:
      - {id: q22, subscale: overall_preference, text: "If it was the {pr2}'s job to reschedule the work, I would want to work with the {robot} again."}
      - {id: q23, subscale: overall_preference, text: "If it was my job to reschedule my work and the {pr2} reschedule the work for the {pr2} and my {human_teammate}, I would want to work with the {robot} again."}
      - {id: q24, subscale: overall_preference, text: "If it was my job to reschedule the work for myself, my {human_teammate}, and the {pr2}, I would want to work with the {robot} again."}
    open_questions:
      - {id: q25, text: "Which of the three scenarios did you prefer and why?"}
      - {id: q26, text: "If you were going to add a robotic assistant to a manufacturing team, to whom would you give the job of rescheduling the work and why?"}
  # Table 3, post-test questionnaire #2: the human co-leader level only (the paper's second
  # experiment).
  - id: allocation_strategy
    title: How you allocated the work
    levels: [human]
    items:
      - {id: q27, text: "I used a different strategy when scheduling when I could only pick which tasks I would perform versus when I could pick which tasks each team member would perform."}
      - {id: q28, text: "When I could only pick which tasks I would perform, I tried to isolate my work (or work separately) from the rest of the team."}
      - {id: q29, text: "When I could pick which tasks each team member would perform, I tried to isolate my work (or work separately) from the rest of the team."}
      - {id: q30, text: "I thought that it would be better if I performed more of the work."}
      - {id: q31, text: "The teammate that performs the most work is the most important member of the team."}
      - {id: q32, text: "The teammate that performs the scheduling is the most important member of the team."}
      - {id: q33, text: "I prefer fetching."}
      - {id: q34, text: "I prefer building."}
demographics: {}
debrief: Thank you for taking part.
notes:
  - "Tables 2 and 3 are asked once each, after the last trial's questionnaire and before demographics (section 4.7: 'the experiment concluded with a final post-test questionnaire')."
  - "Items 22-24 and 27-34 use the study's 5-point agree scale: the paper does not give the number of points."
  - "Items 22-24 form one subscale, overall_preference (Table 2's heading); Table 3's items are analysed one by one in the paper (section 5.2.3), so they have none."
  - "Open questions 25 and 26 are optional, as every open question here unless required: the paper does not say."
  - "In items 22-24, 'robot' also becomes 'human co-leader' for the human level (the paper names only 'PR2' and 'human teammate', but a human-only team has no robot)."
  - "The paper's 'the PR2s job' is read as 'the PR2's job'."

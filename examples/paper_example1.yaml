# The paper's Example 1 (its Fig. 1): a 6 x 8 grid, three targets visited in order,
# the attacker starts in P11, the defender in P41. Both must move every step.
name: paper_example1
grid: {rows: 6, cols: 8, cell_width: 1.0, cell_height: 1.0}
targets: [P23, P35, P57]
attacker: {start: P11}
defenders:
  - {start: P41}
obstacles: []
rules:
  defender_may_stay: false
  attacker_may_stay: false
  capture: same_cell
  neighbourhood: 4
optimal_rules: {enabled: false, alpha: 1.0, beta: 5.0}
semantics: mealy
vmax: 1.0

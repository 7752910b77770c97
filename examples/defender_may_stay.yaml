# The paper's Example 1, except that the defender may stay where it is. It reaches the second
# target P35 in 5 moves, before the attacker can stand there (3 + 3 = 6 moves), and waits on it.
name: paper_example1_defender_stays
grid: {rows: 6, cols: 8, cell_width: 1.0, cell_height: 1.0}
targets: [P23, P35, P57]
attacker: {start: P11}
defenders:
  - {start: P41}
obstacles: []
rules:
  defender_may_stay: true
  attacker_may_stay: false
  capture: same_cell
  neighbourhood: 4
optimal_rules: {enabled: false, alpha: 1.0, beta: 5.0}
semantics: mealy
vmax: 1.0

"""Grid scenarios: YAML model, generation of the GR(1) formulas, the matrix game."""

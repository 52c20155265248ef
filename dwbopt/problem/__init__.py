"""Design problems as plain data: the stroke grid, free coordinates, targets, constraints."""

# The table top and its grid (paper section II-A and V-B), SI units.
# World frame W: a table corner, x and y along the table edges, z up, table top at z = 0.
# The defaults reproduce section V: a 30 x 30 cm table, gripper heights up to 18 cm, 3 cm cells
# -> 10 x 10 x 6 = 600 cells; D = 3 cm (table I); 3 cm pushes (= the local 3x3 grid cell).
# Cells along x/y: ceil(size / cell_size_m) (the grid covers the table); along z:
# floor(max_height_m / cell_size_m). All keys are required and must be positive numbers.
table:
  size_x_m: 0.30        # table top extent along W x
  size_y_m: 0.30        # table top extent along W y
  thickness_m: 0.03     # table top slab, for collision proxies and physics
  max_height_m: 0.18    # highest gripper position above the table top covered by the maps
  cell_size_m: 0.03     # grid cell size along x, y and z
  push_length_m: 0.03   # length of one push = cell size of the object's local 3x3 grid
  D_m: 0.03             # discretization constant D of table I and of the object parts

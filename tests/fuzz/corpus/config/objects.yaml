# One example object per class of table I (paper section II-B1), in class order.
#   name:     unique name
#   class:    SSS SSM SSL SMM SML MMM SLL MML MLL LLL; must agree with dims_m under table I
#             (D from table.yaml: a side <= D is S, <= 2D is M, larger is L)
#   dims_m:   the three bounding-box sides in metres, any order (sorted: smallest -> X,
#             largest -> Z of the object frame)
#   mass_kg:  mass, > 0
#   friction: object-table Coulomb friction coefficient, 0..10
objects:
  - {name: dice,          class: SSS, dims_m: [0.025, 0.025, 0.025], mass_kg: 0.015, friction: 0.5}
  - {name: eraser,        class: SSM, dims_m: [0.025, 0.030, 0.050], mass_kg: 0.030, friction: 0.6}
  - {name: glue_stick,    class: SSL, dims_m: [0.030, 0.030, 0.100], mass_kg: 0.040, friction: 0.5}  # the paper's SSL
  - {name: matchbox,      class: SMM, dims_m: [0.020, 0.040, 0.055], mass_kg: 0.020, friction: 0.5}
  - {name: smartphone,    class: SML, dims_m: [0.010, 0.058, 0.140], mass_kg: 0.150, friction: 0.4}
  - {name: cube_5cm,      class: MMM, dims_m: [0.050, 0.050, 0.050], mass_kg: 0.060, friction: 0.5}
  - {name: book,          class: SLL, dims_m: [0.025, 0.120, 0.180], mass_kg: 0.300, friction: 0.5}
  - {name: juice_box,     class: MML, dims_m: [0.040, 0.055, 0.110], mass_kg: 0.250, friction: 0.5}
  - {name: cereal_box,    class: MLL, dims_m: [0.050, 0.090, 0.130], mass_kg: 0.200, friction: 0.5}
  - {name: shoe_box,      class: LLL, dims_m: [0.080, 0.100, 0.140], mass_kg: 0.350, friction: 0.5}
